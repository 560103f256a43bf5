"""Each error class of smc is raised by its bad input, with the CLI's message."""
import numpy as np
import pytest

import smc
from conftest import EXAMPLES

EXAMPLE2 = EXAMPLES / "example2.toml"


def test_the_hierarchy_mirrors_the_cpp_one():
    for cls in (smc.ConfigError, smc.PluginError, smc.DesignError, smc.InvalidArgument):
        assert issubclass(cls, smc.Error) and issubclass(cls, RuntimeError)
    assert issubclass(smc.UnknownKeyError, smc.ConfigError)
    assert issubclass(smc.CareError, smc.DesignError)
    assert issubclass(smc.InvalidArgument, ValueError)


def test_config_errors_name_the_key_as_the_cli_does(run_cli):
    with pytest.raises(smc.ConfigError) as e:
        smc.design(EXAMPLE2, **{"reaching.rho": -1.0})
    cli = run_cli("design", EXAMPLE2, "--set", "reaching.rho=-1", check=False)
    assert cli.returncode != 0
    # The same message after the origin of the value (keyword argument or --set).
    assert str(e.value).split(": ", 1)[1] in cli.stderr
    with pytest.raises(smc.ConfigError, match=r"<TOML string>:2:\d+"):
        smc.design("title = 'x'\n[plant\nplugin = 'aircraft_longitudinal'\n")
    with pytest.raises(smc.ConfigError, match="leave the key out"):
        smc.design({"title": None})
    with pytest.raises(smc.ConfigError, match="is not a configuration value"):
        smc.design(EXAMPLE2, **{"reaching.rho": object()})
    with pytest.raises(smc.ConfigError, match="no_such.toml"):
        smc.design("no_such.toml")


def test_a_value_of_the_wrong_kind_is_named_as_given_and_where():
    # A Python str is a string, named as such (not the "string list" it becomes), at the
    # keyword argument that gave it, whether dotted or as a dict of the section.
    for overrides, origin in (({"reaching.rho": "abc"}, "keyword argument reaching.rho"),
                              ({"reaching": {"rho": "abc", "lambda": [-3.0, -3.0]}},
                               "keyword argument reaching")):
        with pytest.raises(smc.ConfigError) as e:
            smc.simulate(EXAMPLE2, **overrides)
        # (A dict may name its section or the key in it: "keyword argument reaching[.rho]".)
        assert str(e.value).startswith(origin), str(e.value)
        assert ": reaching.rho: parameter 'rho'" in str(e.value)
        assert 'must be a scalar, got the string "abc"' in str(e.value)
        assert "string list" not in str(e.value)
    with pytest.raises(smc.ConfigError, match=r'the quoted string "1.0" \(a number is written'):
        smc.simulate(EXAMPLE2, **{"reaching.rho": "1.0"})
    # A check against a key the keyword argument changed names that argument.
    with pytest.raises(smc.ConfigError,
                       match=r"^keyword argument simulation.dt: simulation.t_final: "):
        smc.simulate(EXAMPLE2, **{"simulation.dt": 0.0007})


def test_an_unknown_key_suggests_the_nearest():
    with pytest.raises(smc.UnknownKeyError, match="did you mean 'rho'"):
        smc.simulate(EXAMPLE2, **{"reaching.rhoo": 1.0})


def test_plugin_errors_carry_their_kind(tmp_path):
    with pytest.raises(smc.PluginError, match="available: .*aircraft_longitudinal") as e:
        smc.load_plant("aircraft_longitudinall")
    assert e.value.kind == "not_found"
    fake = tmp_path / "fake.so"
    fake.write_text("not a library")
    with pytest.raises(smc.PluginError) as e:
        smc.load_plant(fake)
    assert e.value.kind == "not_a_library"
    with pytest.raises(smc.PluginError, match="plant.plugin"):
        smc.design(EXAMPLE2, **{"plant.plugin": "nope"})


def test_design_errors():
    # A plant with two modes the input cannot reach: no surface places them, none stabilizes.
    uncontrollable = {"plant": {"plugin": "linear", "params": {
        "A": [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]], "B": [[0.0], [0.0], [1.0]]}},
        "reaching": {"law": "unit_vector", "lambda": [-2.0], "rho": 1.0},
        "smoothing": {"kind": "unit_vector_delta", "delta": 0.1}}
    with pytest.raises(smc.DesignError, match="controllable") as surface:
        smc.design(uncontrollable, surface={"designer": "pole_placement", "poles": [-1.0, -2.0]})
    assert surface.value.stage == "surface"
    with pytest.raises(smc.CareError) as care:
        smc.design(uncontrollable, surface={"designer": "lqr", "Q": "identity"})
    assert care.value.stage is None
    with pytest.raises(smc.DesignError) as alone:
        smc.linalg.place(np.diag([1.0, 2.0]), np.array([[1.0], [0.0]]), np.array([-1.0, -2.0]))
    assert alone.value.stage == "none"
    with pytest.raises(smc.CareError):  # An unstable mode B cannot reach.
        smc.linalg.care(np.diag([1.0, -1.0]), np.array([[0.0], [1.0]]), np.eye(2), np.eye(1))
    with pytest.raises(smc.DesignError, match="singular"):
        smc.linalg.lyap(np.diag([1.0, -1.0]), np.eye(2))


def test_invalid_arguments():
    with pytest.raises(smc.InvalidArgument, match="d_Xu") as unknown:
        smc.load_plant("aircraft_longitudinal", d_Xuu=0.1)
    assert (unknown.value.component, unknown.value.parameter) == ("aircraft_longitudinal", "d_Xuu")
    with pytest.raises(smc.InvalidArgument):
        smc.load_plant("aircraft_longitudinal").derivatives(0.0, np.zeros(3), np.zeros(2))
    with pytest.raises(TypeError, match="config must be"):
        smc.design(42)


def test_bad_arguments_name_themselves(tmp_path):
    mc = EXAMPLES / "montecarlo_example2.toml"
    for kwargs, message in (({"samples": -1}, "samples must be a whole number from 1 to"),
                            ({"samples": 2.5}, "samples must be"),
                            ({"samples": 2**64}, "samples must be"),
                            ({"threads": -2}, "threads must be a whole number from 0 to 4096"),
                            ({"seed": "x"}, "seed must be"),
                            ({"seed": 2**64}, "seed must be"),
                            ({"force": "yes"}, "force must be True or False"),
                            ({"out": ""}, "out must name a folder")):
        with pytest.raises(smc.InvalidArgument, match=message):
            smc.montecarlo(mc, **kwargs)
    with pytest.raises(smc.ConfigError, match="give the class PythonPlant, not an instance"):
        smc.design(plant={"plugin": smc.PythonPlant()})
    with pytest.raises(smc.ConfigError, match="has no conjugate"):
        smc.design(surface={"designer": "pole_placement", "poles": [-1 + 1j, -2, -3, -4, -5, -6]})
    with pytest.raises(smc.ConfigError, match="empty string"):
        smc.design("")
    with pytest.raises(smc.InvalidArgument, match="trajectory must be True or False"):
        smc.simulate(trajectory="no")
    with pytest.raises(smc.InvalidArgument, match="1-D"):
        smc.load_plant("aircraft_longitudinal").derivatives(0.0, [[0.0] * 8], [0.0, 0.0])
    with pytest.raises(smc.InvalidArgument, match="d_Xu"):
        smc.load_plant("aircraft_longitudinal", d_Xu="x")  # A plant parameter: InvalidArgument.
    with pytest.raises(smc.InvalidArgument, match="d_Xu"):
        smc.load_plant("aircraft_longitudinal", d_Xu=True)
    with pytest.raises(smc.UnknownKeyError, match="trajectroy"):
        smc.simulate(trajectroy=False)  # A misspelt option is an unknown key, not ignored.
