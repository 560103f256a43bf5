"""Plants from Python: plugins loaded with load_plant(), and plants written in Python."""
import os
import warnings
from dataclasses import dataclass, field
from typing import List, NamedTuple, Optional

import numpy as np

from . import _smc
from ._config import normalize


@dataclass
class PlantInfo:
    """What a plant is: its name, states and inputs (unique names), units and input limits."""
    name: str
    states: List[str]
    inputs: List[str]
    version: str = "1.0.0"
    description: str = ""
    state_units: List[str] = field(default_factory=list)
    input_units: List[str] = field(default_factory=list)
    input_min: List[float] = field(default_factory=list)
    input_max: List[float] = field(default_factory=list)
    #: True when linear_model() is the exact Jacobian of derivatives() (the check then fails
    #: on a mismatch; otherwise a mismatch is a warning).
    linear_model_is_jacobian: bool = False


@dataclass
class Parameter:
    """A plant parameter. `kind` follows from `default` when not given: a number is a
    "scalar", a 1-D sequence a "vector", a 2-D one a "matrix", strings a "string_list". A parameter
    without a default is required. `value` is the configured value (in listings)."""
    name: str
    default: object = None
    unit: str = ""
    description: str = ""
    kind: Optional[str] = None
    value: object = None


class LinearModel(NamedTuple):
    A: np.ndarray
    B: np.ndarray
    states: List[str]
    inputs: List[str]


class OperatingPoint(NamedTuple):
    x: np.ndarray
    u: np.ndarray


class PythonPlant:
    """Base of a plant written in Python, for prototyping before a C++ plugin.

    Implement info() (a PlantInfo) and derivatives(t, x, u) (dx/dt as len(states) numbers);
    optionally parameters() (a list of Parameter), configure(params) (a dict of resolved
    values; raise to refuse one), linear_model() ((A, B); default: central differences of
    derivatives about the operating point), operating_point() ((x, u); default: zeros) and
    actual_inputs(x, u) (the inputs after actuators and limits; default: u clamped).

    smc makes a fresh instance (with no arguments) for every plant it needs, and runs the
    checks of `smc plugins --check` on it when it is registered. Every call takes the GIL, so
    a Python plant is much slower than a C++ one and runs one call at a time.
    """

    _smc_plant = True  # For smc._config, which turns the class into its reference.

    @classmethod
    def _smc_reference(cls):
        return register_plant(cls)

    def info(self):
        raise NotImplementedError(f"{type(self).__name__} must define info()")

    def parameters(self):
        return []

    def configure(self, params):
        pass

    def linear_model(self):
        return None

    def operating_point(self):
        return None

    def actual_inputs(self, x, u):
        return None

    def derivatives(self, t, x, u):
        raise NotImplementedError(f"{type(self).__name__} must define derivatives(t, x, u)")


def _kind_of(value):
    if isinstance(value, str):
        return "string_list"
    if isinstance(value, (list, tuple)) and value and all(isinstance(v, str) for v in value):
        return "string_list"
    array = np.asarray(value)
    return {0: "scalar", 1: "vector", 2: "matrix"}.get(array.ndim, "matrix")


# The helpers the C++ adapter calls: they turn what a plant returns into plain values.

def _info(plant):
    info = plant.info()
    if isinstance(info, dict):
        info = PlantInfo(**info)
    if not isinstance(info, PlantInfo):
        raise TypeError(f"{type(plant).__name__}.info() must return a PlantInfo, not "
                        f"{type(info).__name__}")
    for field_name in ("states", "inputs", "state_units", "input_units", "input_min",
                       "input_max"):
        if isinstance(getattr(info, field_name), (str, bytes)):
            raise TypeError(f"{type(plant).__name__}.info().{field_name} must be a list, not the "
                            f"string {getattr(info, field_name)!r}")
    return {"name": str(info.name), "version": str(info.version),
            "description": str(info.description), "states": [str(s) for s in info.states],
            "state_units": [str(s) for s in info.state_units],
            "inputs": [str(s) for s in info.inputs],
            "input_units": [str(s) for s in info.input_units],
            "input_min": [float(v) for v in info.input_min],
            "input_max": [float(v) for v in info.input_max],
            "linear_model_is_jacobian": bool(info.linear_model_is_jacobian)}


def _parameters(plant):
    out = []
    for p in plant.parameters():
        if not isinstance(p, Parameter):
            raise TypeError(f"{type(plant).__name__}.parameters() must list Parameter objects, "
                            f"not {type(p).__name__}")
        if p.default is not None and np.iscomplexobj(np.asarray(p.default)) or \
                p.kind == "complex_vector":
            raise TypeError(f"{type(plant).__name__} parameter '{p.name}': a plant takes no "
                            "complex parameters (configurations cannot give them); use a matrix "
                            "of [re, im] rows")
        kind = p.kind or (_kind_of(p.default) if p.default is not None else "scalar")
        default = None if p.default is None else normalize(p.default, p.name)
        out.append((p.name, kind, p.description, p.unit, default))
    return out


def _configure(plant, params):
    plant.configure(params)


def _linear_model(plant):
    model = plant.linear_model()
    if model is None:
        return None
    A = np.atleast_2d(np.asarray(model[0], dtype=float))
    B = np.asarray(model[1], dtype=float)
    B = B.reshape(-1, 1) if B.ndim == 1 else B
    if A.ndim != 2 or B.ndim != 2:
        raise TypeError(f"{type(plant).__name__}.linear_model() must return (A, B) as 2-D arrays, "
                        f"got {A.ndim}-D and {B.ndim}-D")
    return (A, B)


def _operating_point(plant):
    point = plant.operating_point()
    if point is None:
        return None
    x, u = (np.atleast_1d(np.asarray(v, dtype=float)) for v in point)
    if x.ndim != 1 or u.ndim != 1:
        raise TypeError(f"{type(plant).__name__}.operating_point() must return (x, u) as 1-D "
                        "arrays")
    return (x, u)


def _actual_inputs(plant, x, u):
    if type(plant).actual_inputs is PythonPlant.actual_inputs:
        return None
    return plant.actual_inputs(x, u)


# Registration and loading.

_registered = {}  # class -> reference
_owners = {}  # reference -> class


def register_plant(cls, name=None):
    """Registers the PythonPlant subclass `cls` and returns its reference, "python:<name>"
    (name: its info().name), which a configuration names as `[plant] plugin = ...` (a class
    given in a dict configuration is registered by itself). The checks of
    `smc plugins --check` run on it with its default parameters when it has no required one;
    a failure raises PluginError and leaves nothing registered, warnings are issued as Python
    warnings. A name already taken by another class is refused (PluginError, kind
    "name_taken"), unless that class has the same module and qualified name (a notebook cell
    run again): the new definition then replaces it."""
    if not (isinstance(cls, type) and issubclass(cls, PythonPlant)):
        raise TypeError(f"register_plant() takes a subclass of smc.PythonPlant, not {cls!r}")
    known = _registered.get(cls)
    if known is not None and (name is None or known == "python:" + name):
        return known
    instance = cls()
    if name is None:
        name = _info(instance)["name"]
    specs = _parameters(instance)  # Refuses a malformed list before anything is registered.
    reference = "python:" + name
    owner = _owners.get(reference)
    # The same module and qualified name is a redefinition (a notebook cell run again); a
    # class made inside a function (<locals>) never is: each call makes another plant.
    redefined = (owner is not None and "<locals>" not in cls.__qualname__ and
                 (owner.__module__, owner.__qualname__) == (cls.__module__, cls.__qualname__))
    if owner is not None and owner is not cls and not redefined:
        error = _smc.PluginError(
            f"plant {reference} is already the plant of class {owner.__qualname__}; give "
            f"{cls.__qualname__} a name of its own in info(), or register it as "
            f"smc.register_plant({cls.__qualname__}, name=\"...\")")
        error.kind = "name_taken"
        raise error
    _smc._register_python_plant(reference, cls)
    try:
        if all(default is not None for _, _, _, _, default in specs):
            _report(load_plant(reference).check(), reference)
    except BaseException:
        if owner is not None:
            _smc._register_python_plant(reference, owner)
        else:
            _smc._unregister_python_plant(reference)
        raise
    _registered.pop(owner, None)
    _registered[cls] = reference
    _owners[reference] = cls
    return reference


def _report(report, reference):
    for item in report.items:
        if item["level"] == "warning":
            warnings.warn(f"plant {reference}: {item['check']}: {item['detail']}", stacklevel=3)
    if not report.passed:
        error = _smc.PluginError(f"plant {reference} fails its checks:\n{report.text}")
        error.kind = "check_failed"
        raise error


class CheckReport(NamedTuple):
    """The findings of `smc plugins --check`: passed, items (level, check, detail), text."""
    passed: bool
    items: list
    text: str


def _vector(name, value):
    array = np.atleast_1d(np.asarray(value, dtype=float))
    if array.ndim != 1:
        raise _smc.InvalidArgument(f"{name} must be a 1-D array, got shape {array.shape}")
    return array


class Plant:
    """A configured plant: a plugin loaded by load_plant(), or a registered Python plant."""

    def __init__(self, handle):
        self._handle = handle
        d = handle.info
        self.info = PlantInfo(**d)

    @property
    def path(self):
        """The library's canonical path (or a Python plant's reference)."""
        return self._handle.path

    @property
    def parameters(self):
        """The parameters it takes, each with its default and configured value."""
        return [Parameter(name, default, unit, description, kind, value)
                for name, kind, description, unit, default, value in self._handle.parameters()]

    def linear_model(self):
        """The nominal model (A, B) about the operating point."""
        A, B = self._handle.linear_model()
        return LinearModel(A, B, list(self.info.states), list(self.info.inputs))

    def operating_point(self):
        """The point (x, u) the nominal model is linearized about."""
        return OperatingPoint(*self._handle.operating_point())

    def derivatives(self, t, x, u):
        """dx/dt = f(t, x, u) of the truth model (x and u 1-D; a number for one input)."""
        return self._handle.derivatives(float(t), _vector("x", x), _vector("u", u))

    def actual_inputs(self, x, u):
        """The inputs as they act on the plant, after actuators and limits."""
        return self._handle.actual_inputs(_vector("x", x), _vector("u", u))

    def check(self):
        """The consistency checks of `smc plugins --check` on this plant, as configured."""
        d = self._handle.check()
        return CheckReport(d["passed"], d["items"], d["text"])

    def __repr__(self):
        return (f"<smc.Plant {self.info.name} {self.info.version}: {len(self.info.states)} "
                f"states, {len(self.info.inputs)} inputs>")


def load_plant(plant, **params):
    """A plant, configured with `params` (its defaults for the rest).

    plant: a plugin's name (looked up on SMC_PLUGIN_PATH and the shipped plugins), a path to
    a .so, a PythonPlant subclass (registered first), or a reference "python:<name>".
    Raises PluginError when it cannot be found, loaded or trusted, InvalidArgument for a
    parameter it does not take or a bad value.
    """
    if isinstance(plant, type):
        plant = register_plant(plant)
    elif isinstance(plant, os.PathLike):
        plant = os.fspath(plant)
    if not isinstance(plant, str):
        raise TypeError(f"load_plant() takes a name, a path or a PythonPlant subclass, not "
                        f"{type(plant).__name__}")
    try:
        values = {k: normalize(v, k) for k, v in params.items()}
    except _smc.ConfigError as e:  # A plant parameter's value, not a configuration key.
        raise _smc.InvalidArgument(str(e)) from None
    return Plant(_smc._load_plant(plant, values))


def check_plant(plant, **params):
    """load_plant(plant, **params).check(): the findings of `smc plugins --check`."""
    return load_plant(plant, **params).check()


__all__ = ["PlantInfo", "Parameter", "LinearModel", "OperatingPoint", "PythonPlant", "Plant",
           "CheckReport", "load_plant", "check_plant", "register_plant"]
