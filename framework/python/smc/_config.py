"""What the study functions take as a configuration, in the form the C++ core reads."""
import os
from collections.abc import Mapping

import numpy as np

from . import _smc


def normalize(value, where):
    """A Python value as the core's configuration values: bool, int, float, str, lists, dicts.

    NumPy arrays become (nested) lists, complex pole sets [re, |im|] pairs, paths strings, and a
    PythonPlant subclass the reference ("python:<name>") it is registered under.
    """
    if isinstance(value, np.ndarray):
        return normalize(value.tolist(), where)
    if isinstance(value, np.generic):
        return normalize(value.item(), where)
    if isinstance(value, (complex, np.complexfloating)):
        raise _smc.ConfigError(f"{where}: a complex number is not a configuration value; give "
                               "complex poles in a list (a pole set)")
    # A PythonPlant (smc._plant, which stands on this module) says so by _smc_plant.
    if getattr(value, "_smc_plant", False) and not isinstance(value, type):
        raise _smc.ConfigError(f"{where}: give the class {type(value).__name__}, not an "
                               "instance: smc makes a fresh instance for every plant it needs")
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if isinstance(value, type) and getattr(value, "_smc_plant", False):
        return value._smc_reference()
    if isinstance(value, Mapping):
        return {str(k): normalize(v, f"{where}.{k}" if where else str(k)) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        if any(isinstance(v, (complex, np.complexfloating)) for v in value):
            return _poles(value, where)
        return [normalize(v, f"{where}[{i}]") for i, v in enumerate(value)]
    return value


def _poles(values, where):
    """A pole set with complex numbers as the configuration writes it: reals as numbers, each
    conjugate pair once as [re, |im|] (it counts as two poles)."""
    values = [complex(v) for v in values]
    out, pending = [], []
    for v in values:
        if v.imag == 0.0:
            out.append(v.real)
        elif v.imag > 0.0:
            out.append([v.real, v.imag])
            pending.append(v.conjugate())
    for v in values:
        if v.imag < 0.0:
            if v not in pending:
                raise _smc.ConfigError(f"{where}: the complex pole {v} has no conjugate "
                                       f"{v.conjugate()}; complex poles come in pairs")
            pending.remove(v)
    if pending:
        raise _smc.ConfigError(f"{where}: the complex pole {pending[0].conjugate()} has no "
                               f"conjugate {pending[0]}; complex poles come in pairs")
    return out


def resolve(config, overrides):
    """(kind, payload, overrides) for the core.

    config: None (the embedded paper example 2), a path (str or os.PathLike), TOML text (a str
    with a newline or an '='), or a dict with the TOML's keys. overrides: dotted keys (or '__'
    for the dots) to values, set as `smc ... --set key=value` sets them.
    """
    if config is None:
        kind, payload = "default", None
    elif isinstance(config, os.PathLike):
        kind, payload = "file", os.fspath(config)
    elif isinstance(config, str):
        if not config.strip():
            raise _smc.ConfigError("the configuration is an empty string; give a path, TOML "
                                   "text, a dict, or None for the embedded paper example 2")
        text = "\n" in config or "=" in config
        kind, payload = ("text", config) if text else ("file", config)
    elif isinstance(config, Mapping):
        kind, payload = "dict", normalize(config, "")
    else:
        raise TypeError("config must be None, a path, TOML text or a dict, not "
                        f"{type(config).__name__}")
    keys = {key.replace("__", "."): normalize(value, key) for key, value in overrides.items()}
    return kind, payload, keys


def whole(name, value, minimum, maximum, optional=False, hint=""):
    """`value` checked as a whole number from minimum to maximum (None passes when optional)."""
    if value is None and optional:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or \
            not minimum <= value <= maximum:
        raise _smc.InvalidArgument(f"{name} must be a whole number from {minimum} to {maximum}"
                                   f"{hint}, got {value!r}")
    return int(value)


def flag(name, value):
    """`value` checked as True or False."""
    if not isinstance(value, (bool, np.bool_)):
        raise _smc.InvalidArgument(f"{name} must be True or False, got {value!r}")
    return bool(value)


def folder(out):
    """The output folder argument as a string ("" for none)."""
    if out is None:
        return ""
    path = os.fspath(out)
    if not path:
        raise _smc.InvalidArgument("out must name a folder; leave it out (None) to write nothing")
    return path
