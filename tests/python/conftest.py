"""Shared fixtures of the Python suite. CTest sets SMC_BIN (the smc tool), SMC_SOURCE_DIR,
SMC_TEMPLATE_PLUGIN_DIR (the plugin template built as a plugin) and PYTHONPATH."""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("SMC_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
EXAMPLES = SOURCE / "plants" / "aircraft_longitudinal" / "examples"
TEMPLATE = SOURCE / "plugins" / "template"
REFERENCE = SOURCE / "tests" / "data"


def montecarlo_section(key, low, high, samples, seed):
    """A [montecarlo] section drawing `key` uniformly from [low, high]."""
    return (f"\n[montecarlo]\nsamples = {samples}\nseed = {seed}\n[[montecarlo.parameters]]\n"
            f"key = \"{key}\"\ndistribution = \"uniform\"\nmin = {low}\nmax = {high}\n")


@pytest.fixture(scope="session")
def smc_bin():
    path = os.environ.get("SMC_BIN")
    if not path:
        pytest.fail("SMC_BIN is not set: run the suite through ctest")
    return path


@pytest.fixture(scope="session")
def template_plugins():
    folder = os.environ.get("SMC_TEMPLATE_PLUGIN_DIR")
    if not folder:
        pytest.fail("SMC_TEMPLATE_PLUGIN_DIR is not set: run the suite through ctest")
    return pathlib.Path(folder)


@pytest.fixture(scope="session")
def run_cli(smc_bin):
    """Runs the smc tool; returns the CompletedProcess (text)."""
    def run(*args, env=None, check=True):
        full_env = dict(os.environ, **(env or {}))
        if os.environ.get("SMC_SANITIZER_PRELOAD"):
            full_env.pop("LD_PRELOAD", None)  # The tool links its own sanitizer runtime.
        result = subprocess.run([smc_bin, *map(str, args)], capture_output=True, text=True,
                                env=full_env)
        if check and result.returncode != 0:
            raise AssertionError(f"smc {' '.join(map(str, args))} exited {result.returncode}:\n"
                                 f"{result.stderr}")
        return result
    return run


@pytest.fixture(scope="session")
def aircraft_reference():
    return json.loads((REFERENCE / "aircraft.json").read_text())


@pytest.fixture(scope="session")
def es_plants():
    return json.loads((REFERENCE / "es_plants.json").read_text())["plants"]
