"""smc: design, simulate, tune and compare sliding-mode controllers from Python.

The module binds smc's C++ core: the same design chain, simulator and studies as the `smc`
command, with NumPy arrays in and out. A configuration is a path, TOML text or a dict with the
TOML's keys (None: the embedded paper example 2), and keyword arguments override its dotted
keys, as `--set` does; a dict merges into the table at its key (the keys it does not name are
kept), smc.replace() replaces the table whole, None removes a key:

    import smc
    design = smc.design()                                  # paper example 2
    run = smc.simulate("my.toml", **{"reaching.rho": 5.0})  # or reaching__rho=5.0
    run = smc.simulate("plant.toml", plant=MyPlant)        # a PythonPlant, the rest of [plant] kept
    run.trajectory["h"], run.metric("tracking.h.max_abs_error")

The functions share the keywords out, force, threads, seed, samples, resume, degrees and
trajectory: each takes those that mean something for it and refuses the others
(InvalidArgument, with the reason).
"""
from . import _smc
from ._smc import (CareError, ConfigError, DesignError, Error, InvalidArgument, PluginError,
                   UnknownKeyError)
from ._smc import DEFAULTS
from . import linalg
from ._smc import study
from . import _keywords
from ._config import Replace, replace
from ._config import flag as _flag
from ._config import folder as _out
from ._config import resolve as _resolve
from ._config import whole as _whole
from ._location import PLUGIN_FOLDER as _PLUGIN_FOLDER
from ._plant import (CheckReport, LinearModel, OperatingPoint, Parameter, Plant, PlantInfo,
                     PythonPlant, check_plant, load_plant, register_plant)
from ._results import Comparison, Design, MonteCarlo, Simulation, Tuning

__version__ = "0.1.0"

_smc._set_plugin_folder(_PLUGIN_FOLDER)


def _threads(threads):
    return _whole("threads", threads, 0, 4096, hint=" (0: the machine's)")


def _seed(seed):
    return _whole("seed", seed, 0, 2**64 - 1, optional=True)


def design(config=None, /, **overrides):
    """Designs the controller of `config`: the surface, the reaching law and the feedforward.

    Returns a Design (matrices as NumPy arrays; .json is `smc design --json`'s document).
    Raises ConfigError, PluginError or DesignError (CareError) with the CLI's messages, and
    InvalidArgument for a keyword of the other functions (threads, out, ...) with the reason.
    """
    _keywords.refuse("design", overrides)
    return Design(_smc._design(*_resolve(config, overrides)))


def simulate(config=None, /, *, out=None, force=False, degrees=False, trajectory=True,
             **overrides):
    """Designs and flies `config` once. A run that diverges or whose plant fails is a result
    (outcome "diverged" or "plant_error"), not an exception.

    out: a folder to write trajectory.csv, summary.json and the figures into, as
    `smc simulate --out` does (force: replace a non-empty one; degrees: angles in degrees).
    trajectory=False keeps no trajectory (metrics only, faster). Returns a Simulation.
    Raises InvalidArgument for force or degrees without out, and for threads, seed, samples
    or resume (with the reason).
    """
    _keywords.refuse("simulate", overrides)
    _keywords.need_out("simulate", out, force=force, degrees=degrees)
    kind, payload, keys = _resolve(config, overrides)
    return Simulation(_smc._simulate(kind, payload, keys, _out(out), _flag("force", force),
                                     _flag("degrees", degrees), _flag("trajectory", trajectory)))


def tune(config, /, *, seed=None, threads=0, out=None, force=False, **overrides):
    """Tunes the variables of `config`'s [tune] section (NLopt) against its objective and
    constraints over its scenarios, as `smc tune` does. threads=0: the machine's. Ctrl-C stops
    it (KeyboardInterrupt). Returns a Tuning; with `out`, writes the CLI's files there too.
    Raises InvalidArgument for force without out, and for samples, resume, degrees or
    trajectory (with the reason)."""
    _keywords.refuse("tune", overrides)
    _keywords.need_out("tune", out, force=force)
    kind, payload, keys = _resolve(config, overrides)
    return Tuning(_smc._tune(kind, payload, keys, _seed(seed), _threads(threads), _out(out),
                             _flag("force", force)))


def compare(grid, /, *, threads=0, out=None, force=False, **overrides):
    """Flies every variant of the [compare] grid on every scenario, as `smc compare` does.
    Returns a Comparison; with `out`, writes compare.md/.csv/.json and the figures there.
    Raises InvalidArgument for force without out, and for seed, samples, resume, degrees or
    trajectory (with the reason)."""
    _keywords.refuse("compare", overrides)
    _keywords.need_out("compare", out, force=force)
    kind, payload, keys = _resolve(grid, overrides)
    return Comparison(_smc._compare(kind, payload, keys, _threads(threads), _out(out),
                                    _flag("force", force)))


def montecarlo(config, /, *, samples=None, seed=None, threads=0, out=None, force=False,
               resume=False, **overrides):
    """Flies `samples` plants drawn from [montecarlo]'s distributions, as `smc montecarlo`
    does (the same bits for a seed, whatever `threads`). Returns a MonteCarlo; with `out`,
    streams samples.csv and writes the report there (resume: continue an interrupted run).
    Raises InvalidArgument for force or resume without out, or both, and for degrees or
    trajectory (with the reason)."""
    _keywords.refuse("montecarlo", overrides)
    _keywords.need_out("montecarlo", out, force=force, resume=resume)
    if force and resume:
        raise InvalidArgument("montecarlo(): resume=True keeps the folder's samples and "
                              "force=True would replace them: give one")
    kind, payload, keys = _resolve(config, overrides)
    return MonteCarlo(_smc._montecarlo(kind, payload, keys,
                                       _whole("samples", samples, 1, 10**9, optional=True),
                                       _seed(seed), _threads(threads), _out(out),
                                       _flag("force", force), _flag("resume", resume)))


__all__ = ["design", "simulate", "tune", "compare", "montecarlo", "replace", "Replace",
           "load_plant", "check_plant", "register_plant", "PythonPlant", "PlantInfo", "Parameter",
           "Plant", "LinearModel", "OperatingPoint", "CheckReport", "Design", "Simulation",
           "Tuning", "Comparison", "MonteCarlo", "Error", "ConfigError", "UnknownKeyError",
           "PluginError", "DesignError", "CareError", "InvalidArgument", "linalg", "DEFAULTS", "study"]
