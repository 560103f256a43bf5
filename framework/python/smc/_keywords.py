"""The keywords the study functions share (out, force, threads, seed, samples, resume,
degrees, trajectory). Each function takes those that mean something for it; the others are
refused with the reason, never read as configuration keys nor ignored."""
from . import _smc
from ._config import flag

COMMON = ("out", "force", "threads", "seed", "samples", "resume", "degrees", "trajectory")

_SAMPLES = "only montecarlo() draws samples"
_RESUME = "only montecarlo() resumes (an interrupted run in its out= folder)"
_NO_FILE = ("design() writes no file: its .json is the document `smc design --json` prints "
            "(json.dump(d.json, f) writes it)")

# function -> keyword -> why the function does not take it.
_REFUSED = {
    "design": {
        "out": _NO_FILE,
        "force": _NO_FILE,
        "threads": "a design is one computation, on one thread",
        "seed": "a design draws nothing at random",
        "samples": _SAMPLES,
        "resume": _RESUME,
        "degrees": "design() draws no figures; simulate(out=..., degrees=True) does",
        "trajectory": "design() flies nothing; simulate() keeps the trajectory",
    },
    "simulate": {
        "threads": "one flight runs on one thread; fly several at once on Python threads "
                   "(simulate() releases the GIL), or as compare() or montecarlo(threads=...)",
        "seed": "a flight's noise seed is the configuration's simulation.noise.seed "
                "(simulation__noise__seed=...)",
        "samples": _SAMPLES,
        "resume": _RESUME,
    },
    "tune": {
        "samples": "tune() draws no samples: its budgets are tune.global_evaluations and "
                   "tune.local_evaluations",
        "resume": _RESUME + "; a tune starts again",
        "degrees": "only simulate() draws its figures in degrees",
        "trajectory": "tune() keeps no trajectory; fly the tuned point with "
                      "simulate(t.tuned_toml)",
    },
    "compare": {
        "seed": "compare() flies every variant of a scenario on its configured noise seed "
                "(simulation.noise.seed), so that they meet the same noise",
        "samples": _SAMPLES,
        "resume": _RESUME + "; a comparison starts again",
        "degrees": "only simulate() draws its figures in degrees",
        "trajectory": "compare() keeps no trajectory; out= writes each run's, or fly one "
                      "variant with simulate()",
    },
    "montecarlo": {
        "degrees": "only simulate() draws its figures in degrees",
        "trajectory": "montecarlo() keeps no trajectory (samples.csv has each sample's "
                      "metrics); fly one sample with simulate() and its keys",
    },
}


def refuse(function, overrides):
    """Raises InvalidArgument for the first of the common keywords in `overrides` (the
    keyword arguments `function` did not take as its own), with the reason."""
    for name in COMMON:
        if name in overrides:
            raise _smc.InvalidArgument(f"{function}() takes no {name}=: "
                                       f"{_REFUSED[function][name]}")


def need_out(function, out, **flags):
    """Raises InvalidArgument for a flag set (force, resume, degrees) that acts on the output
    folder when there is none, instead of ignoring it (and for a flag not True or False)."""
    for name, value in flags.items():
        if flag(name, value) and out is None:
            raise _smc.InvalidArgument(f"{function}(): {name}=True acts on the out= folder; "
                                       f"give out=DIR, or leave {name} out")
