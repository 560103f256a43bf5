"""smc.tune(), smc.compare() and smc.montecarlo(): the CLI's results, as Python objects."""
import json

import numpy as np
import pytest

import smc
from conftest import TEMPLATE, montecarlo_section

EXAMPLE = (TEMPLATE / "example.toml").read_text()

TUNE = EXAMPLE + """
[tune]
global = "GN_ISRES"
local = "LN_COBYLA"
global_evaluations = 20
local_evaluations = 10
seed = 4
[[tune.variables]]
key = "reaching.rho"
min = 0.5
max = 6.0
[[tune.variables]]
key = "smoothing.delta"
min = 0.005
max = 0.5
log = true
"""

GRID = EXAMPLE + """
[compare]
rank_by = "max_abs_error.x"
[[compare.reaching]]
name = "uv"
[[compare.reaching]]
name = "st"
unset = ["reaching"]
set = { reaching = { law = "super_twisting", k1 = 1.5, k2 = 1.1 } }
[[compare.scenario]]
name = "nominal"
[[compare.scenario]]
name = "heavy"
set = { "plant.params.m" = 1.6 }
"""

MONTECARLO = EXAMPLE + montecarlo_section("plant.params.c", 0.1, 1.0, samples=12, seed=9)


@pytest.fixture(autouse=True)
def template_path(monkeypatch, template_plugins):
    monkeypatch.setenv("SMC_PLUGIN_PATH", str(template_plugins))


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_tune_finds_the_clis_point(tmp_path, run_cli):
    config = write(tmp_path, "tune.toml", TUNE)
    t = smc.tune(config)
    run_cli("tune", config, "--out", tmp_path / "cli")
    cli = json.loads((tmp_path / "cli" / "tuning.json").read_text())
    assert t.values == {v["key"]: v["value"] for v in cli["variables"]}
    assert t.feasible == cli["best"]["feasible"]
    assert t.objective == cli["best"]["objective"]
    assert t.config["reaching"]["rho"] == t.values["reaching.rho"]
    # The tuned configuration flies as it is.
    assert smc.simulate(t.tuned_toml).completed


def test_compare_gives_the_clis_table(tmp_path, run_cli):
    grid = write(tmp_path, "grid.toml", GRID)
    c = smc.compare(grid, threads=2)
    run_cli("compare", grid, "--out", tmp_path / "cli")
    assert c.csv == (tmp_path / "cli" / "compare.csv").read_text()
    assert len(c.json["rows"]) == 4
    assert [r["variant"] for r in c.ranking] == \
        [r["variant"] for r in json.loads((tmp_path / "cli" / "compare.json").read_text())["ranking"]]
    assert len(c.columns[next(iter(c.columns))]) == 4


def test_montecarlo_is_the_same_bits_as_the_cli_whatever_the_threads(tmp_path, run_cli):
    config = write(tmp_path, "mc.toml", MONTECARLO)
    one = smc.montecarlo(config, threads=1)
    two = smc.montecarlo(config, threads=2, out=tmp_path / "py")
    assert one.csv == two.csv == (tmp_path / "py" / "samples.csv").read_text()
    run_cli("montecarlo", config, "--out", tmp_path / "cli", "--threads", "2")
    assert one.csv == (tmp_path / "cli" / "samples.csv").read_text()
    c = one.columns["plant.truth.c"]  # A sampled plant parameter is the truth's.
    assert len(c) == 12 and np.all((c >= 0.1) & (c <= 1.0))
    fewer = smc.montecarlo(config, samples=5, seed=9)
    assert fewer.csv.splitlines() == one.csv.splitlines()[:6]  # Sample i depends on (seed, i).


def test_bad_studies_are_config_errors(tmp_path):
    with pytest.raises(smc.ConfigError, match="no \\[montecarlo\\]"):
        smc.montecarlo(EXAMPLE)
    with pytest.raises(smc.InvalidArgument, match="samples must be a whole number from 1"):
        smc.montecarlo(MONTECARLO, samples=0)
    with pytest.raises(smc.ConfigError, match="compare"):
        smc.compare(EXAMPLE)
    with pytest.raises(smc.ConfigError, match="tune"):
        smc.tune(EXAMPLE)


def test_ctrl_c_stops_a_study_with_keyboard_interrupt():
    import os
    import signal
    import threading
    import time
    many = MONTECARLO.replace("samples = 12", "samples = 200000")
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        smc.montecarlo(many, threads=2)
    timer.join()
    assert time.perf_counter() - start < 30.0  # Stopped, not run to the end.


def test_ctrl_c_reaches_the_main_threads_study_while_another_thread_runs_one():
    import os
    import signal
    import threading
    import time
    many = MONTECARLO.replace("samples = 12", "samples = 200000")
    side = threading.Thread(target=smc.montecarlo, args=(MONTECARLO,), kwargs={"threads": 1})
    timer = threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    side.start()  # Ends well before the signal, while the main study runs.
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        smc.montecarlo(many, threads=1)
    side.join()
    timer.join()
    assert time.perf_counter() - start < 30.0
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # Given back.


def test_an_output_folder_may_end_with_a_slash(tmp_path, run_cli):
    r = smc.montecarlo(MONTECARLO, out=str(tmp_path / "py") + "/")
    assert (tmp_path / "py" / "samples.csv").read_text() == r.csv
    run_cli("simulate", TEMPLATE / "example.toml", "--out", str(tmp_path / "cli") + "/")
    assert (tmp_path / "cli" / "trajectory.csv").is_file()
