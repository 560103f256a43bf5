"""What the study functions take as a configuration, in the form the C++ core reads."""
import os
from collections.abc import Mapping

import numpy as np


def _is_plant_class(value):
    from ._plant import PythonPlant
    return isinstance(value, type) and issubclass(value, PythonPlant)


def normalize(value, where):
    """A Python value as the core's configuration values: bool, int, float, str, lists, dicts.

    NumPy arrays become (nested) lists, complex numbers [re, im] pairs, paths strings, and a
    PythonPlant subclass the reference ("python:<name>") it is registered under.
    """
    if isinstance(value, np.ndarray):
        return normalize(value.tolist(), where)
    if isinstance(value, np.generic):
        return normalize(value.item(), where)
    if isinstance(value, complex):
        return [value.real, value.imag]
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if _is_plant_class(value):
        from ._plant import register_plant
        return register_plant(value)
    if isinstance(value, Mapping):
        return {str(k): normalize(v, f"{where}.{k}" if where else str(k)) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [normalize(v, f"{where}[{i}]") for i, v in enumerate(value)]
    return value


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
        text = "\n" in config or "=" in config
        kind, payload = ("text", config) if text else ("file", config)
    elif isinstance(config, Mapping):
        kind, payload = "dict", normalize(config, "")
    else:
        raise TypeError("config must be None, a path, TOML text or a dict, not "
                        f"{type(config).__name__}")
    keys = {key.replace("__", "."): normalize(value, key) for key, value in overrides.items()}
    return kind, payload, keys
