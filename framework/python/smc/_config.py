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


class Replace:
    """A table that replaces the one at its key whole (smc.replace()), where a dict merges."""

    _smc_replace = True  # For the core (config_overrides.cc), which replaces the table.

    def __init__(self, table, where=""):
        self.table = normalize(table, where)

    def __repr__(self):
        return f"smc.replace({self.table!r})"


def replace(table):
    """`table` (a dict) to replace the table of its keyword whole: the keys and sub-tables it
    does not name are dropped, where a plain dict merges into the table and keeps them.

        smc.design(reaching=smc.replace({"law": "super_twisting", "k1": 2.0, "k2": 1.0}))

    Raises TypeError for anything but a dict (a Mapping), ConfigError for a value a
    configuration cannot hold (at the call that takes it).
    """
    if not isinstance(table, Mapping):
        raise TypeError(f"smc.replace() takes a dict (the table that replaces the old one), not "
                        f"{type(table).__name__}")
    return Replace(table)


def _override(key, value):
    """An override as the core takes it: a Python plant class given for `plant` is the plant's
    plugin (the rest of [plant] kept), a Replace's table normalized, any other value too."""
    if key == "plant" and isinstance(value, type) and getattr(value, "_smc_plant", False):
        return "plant.plugin", normalize(value, key)
    if isinstance(value, Replace):
        return key, value
    return key, normalize(value, key)


def resolve(config, overrides):
    """(kind, payload, overrides) for the core.

    config: None (the embedded paper example 2), a path (str or os.PathLike), TOML text (a str
    with a newline or an '='), or a dict with the TOML's keys. overrides: dotted keys (or '__'
    for the dots) to values, set as `smc ... --set key=value` sets them; a dict merges into the
    table at its key, smc.replace() replaces it, None removes the key (the core applies them:
    config_overrides.h). `plant=<PythonPlant subclass>` is `plant.plugin=<it>`. A key given in
    two spellings (plant.plugin and plant__plugin) is refused (ConfigError).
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
    keys, spelt = {}, {}
    for given, value in overrides.items():
        key, value = _override(given.replace("__", "."), value)
        if key in keys:
            raise _smc.ConfigError(f"keyword arguments {spelt[key]} and {given} both set {key}; "
                                   "give it once")
        keys[key], spelt[key] = value, given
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
