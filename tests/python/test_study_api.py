"""The study API from Python, and a dict read straight into a study Problem: the same bits as
`smc simulate` of the file and as the path route."""
import json
import tomllib

import numpy as np
import pytest

import smc
from conftest import EXAMPLES, SOURCE


def _cli_summary(run_cli, path, tmp_path):
    out = tmp_path / "cli"
    run_cli("simulate", path, "--out", out, check=False)  # A run that does not settle exits 5.
    return json.loads((out / "summary.json").read_text())


@pytest.mark.parametrize("path", [EXAMPLES / "example2.toml",
                                  SOURCE / "plants" / "linear" / "examples" / "es_aircraft.toml",
                                  SOURCE / "plants" / "flexible_joint" / "examples" / "step.toml",
                                  SOURCE / "plants" / "flexible_joint" / "examples" / "integral.toml"],
                         ids=["example2", "es_aircraft_mimo", "flexible_joint", "integral_action"])
def test_a_dict_flies_to_the_bits_of_the_cli_and_of_the_path(run_cli, tmp_path, path):
    config = tomllib.loads(path.read_text())
    assert smc._smc._takes_directly(smc._config.normalize(config, ""))  # No compose, no TOML.
    direct = smc.simulate(config)
    by_path = smc.simulate(path)
    cli = _cli_summary(run_cli, path, tmp_path)
    assert direct.summary["metrics"] == cli["metrics"] == by_path.summary["metrics"]
    assert direct.summary["verdict"] == cli["verdict"]
    for name in ("K", "G", "Phi", "L", "sliding_poles", "closed_loop_poles"):
        assert np.array_equal(getattr(direct.design, name), getattr(by_path.design, name)), name
    design_json = {k: v for k, v in direct.design.json.items() if k not in ("config", "config_source")}
    assert design_json == {k: v for k, v in by_path.design.json.items() if k not in ("config", "config_source")}
    assert np.array_equal(direct.data, by_path.data)


def test_the_embedded_default_as_a_dict_is_example2():
    config = tomllib.loads((EXAMPLES / "example2.toml").read_text())
    direct, default = smc.design(config).json, smc.design().json
    for key in ("K", "G", "L", "sliding_poles", "closed_loop_poles_linear", "rho"):
        assert direct[key] == default[key], key


def test_a_bad_value_of_the_direct_route_names_its_dotted_key():
    config = tomllib.loads((EXAMPLES / "example2.toml").read_text())
    config["reaching"]["rho"] = "abc"
    with pytest.raises(smc.ConfigError, match=r'^<dict>: reaching.rho: .*must be a scalar, '
                                              r'got the string "abc"'):
        smc.simulate(config)
    config["reaching"]["rho"] = -1.0
    with pytest.raises(smc.ConfigError, match=r"^<dict>: reaching.rho: .*>= 0|> 0"):
        smc.simulate(config)
    config["reaching"]["rho"] = 10.0
    config["reaching"]["rhoo"] = 1.0
    with pytest.raises(smc.UnknownKeyError, match="did you mean 'rho'"):
        smc.simulate(config)
    del config["reaching"]["rhoo"]
    config["simulation"]["t_final"] = "long"
    with pytest.raises(smc.ConfigError, match="simulation.t_final: must be a number"):
        smc.simulate(config)


@pytest.mark.parametrize("section,key,value", [("reaching", "rho", 1e20),
                                               ("surface", "Q", [[1e16] + [0.0] * 7] + [[0.0] * 8] * 7),
                                               ("smoothing", "delta", 1e300)])
def test_a_gain_too_large_to_design_with_is_refused_alike_by_dict_and_file(section, key, value):
    config = tomllib.loads((EXAMPLES / "example2.toml").read_text())
    config.setdefault(section, {})[key] = value
    assert smc._smc._takes_directly(smc._config.normalize(config, ""))
    with pytest.raises(smc.ConfigError, match=rf"^<dict>: {section}.{key}: has an entry of "
                                              r"magnitude .* above the 1e\+?15"):
        smc.design(config)
    # The file route (overrides through compose) says the same of the same value.
    with pytest.raises(smc.ConfigError, match=rf"{section}.{key}: has an entry of magnitude .* "
                                              r"above the 1e\+?15"):
        smc.design(EXAMPLES / "example2.toml", **{section: {key: value}})


def test_the_study_api_designs_and_flies_a_problem():
    plant = smc.load_plant("aircraft_longitudinal")
    problem = smc.study.Problem()
    problem.designer = smc.study.Choice("lqr", {"Q": "identity"})
    problem.law = smc.study.Choice("unit_vector", {"lambda": [-3.0, -3.0], "rho": 10.0})
    problem.smoothing = smc.study.Choice("unit_vector_delta", {"delta": 0.5})
    problem.nonlinear_on = "state"
    problem.tracked_outputs = ["h"]
    problem.reference = smc.study.Choice("ramp_hold", {"rate": 50.0, "hold_after": 4.0})
    problem.simulation.t_final = 15.0
    problem.simulation.dt = 0.001
    prepared = smc.study.PreparedProblem(plant, problem)
    e = smc.study.evaluate(prepared)
    assert e.outcome == "completed"
    # The same numbers as the configuration of example 2.
    run = smc.simulate(EXAMPLES / "example2.toml", trajectory=False)
    assert np.array_equal(e.design["K"], run.design.K)
    assert e.metrics["tracking"]["h"] == run.summary["metrics"]["tracking"]["h"]
    softer = smc.study.evaluate(prepared, {"reaching.rho": 5.0}, trajectory=True)
    assert softer.columns[0] == "t" and softer.data.shape[1] == len(softer.columns)
    # Rows are samples: the time column starts at 0 and steps by dt (as trajectory.csv).
    assert softer.data[0, 0] == 0.0 and np.all(np.diff(softer.data[:, 0]) > 0)
    assert softer.data[-1, 0] == pytest.approx(15.0)
    changed = smc.study.with_overrides(problem, {"reaching.rho": 5.0})
    assert changed.law.parameters["rho"] == 5.0 and problem.law.parameters["rho"] == 10.0
    with pytest.raises(smc.InvalidArgument):
        smc.study.evaluate(prepared, {"nogroup.rho": 1.0})


def test_the_study_api_flies_integral_action_and_integral_sliding():
    plant = smc.load_plant("flexible_joint")
    problem = smc.study.Problem()
    problem.law = smc.study.Choice("unit_vector", {"lambda": [-5.0], "rho": 20.0})
    problem.smoothing = smc.study.Choice("unit_vector_delta", {"delta": 0.05})
    problem.tracked_outputs = ["q1"]
    problem.reference = smc.study.Choice("step", {"value": 1.0})
    problem.simulation.t_final = 40.0
    problem.simulation.dt = 0.0005
    plain = smc.study.evaluate(smc.study.PreparedProblem(plant, problem))
    problem.integral = True
    prepared = smc.study.PreparedProblem(plant, problem)
    assert prepared.A.shape == (4, 4)  # The plant's model; the design's is augmented.
    e = smc.study.evaluate(prepared)
    assert e.design["states"][0] == "int_q1" and len(e.design["states"]) == 5
    # Gravity at 1 rad is unmodelled: an offset without integral action, none with it.
    assert abs(plain.metrics["tracking"]["q1"]["final"]) > 0.05
    assert abs(e.metrics["tracking"]["q1"]["final"]) < 1e-9
    # The same as the file that says so.
    run = smc.simulate(SOURCE / "plants" / "flexible_joint" / "examples" / "integral.toml",
                       trajectory=False)
    assert e.metrics["tracking"]["q1"] == run.summary["metrics"]["tracking"]["q1"]
    problem.integral, problem.integral_sliding = False, True
    sliding = smc.study.evaluate(smc.study.PreparedProblem(plant, problem), trajectory=True)
    s1 = sliding.data[:, sliding.columns.index("s1")]
    assert s1[0] == 0.0  # Zero from the first sample: no reaching phase.


def test_the_study_api_sets_how_the_law_is_flown():
    problem = smc.study.Problem()
    assert problem.discretization == "emulated" and problem.predict_disturbance
    problem.discretization = "implicit"
    problem.simulation.control_delay = 1
    assert problem.discretization == "implicit" and problem.simulation.control_delay == 1
    with pytest.raises(smc.InvalidArgument, match="discretization must be"):
        problem.discretization = "implict"
    with pytest.raises(smc.InvalidArgument, match="control_delay must be"):
        problem.simulation.control_delay = -1
    # A dict's sampled-law refusal is located at its key (not at [simulation]).
    config = tomllib.loads((EXAMPLES / "sampled_aircraft.toml").read_text())
    for section in ("compare", "requirements"):
        config.pop(section)
    config["reaching"] = {"law": "power_rate", "k": 1.0, "alpha": 0.5,
                          "discretization": "implicit"}
    with pytest.raises(smc.ConfigError, match=r"<dict>: reaching\.discretization: .*power_rate"):
        smc.simulate(config)
    # The shipped example, from Python: the implicit law slides without switching.
    run = smc.simulate(EXAMPLES / "sampled_aircraft.toml", trajectory=False)
    assert run.summary["verdict"]["passed"]
    assert run.summary["metrics"]["chatter"]["sliding"]["s1"]["sign_switch_rate"] == 0.0
    assert "implicit on the sampled model" in run.summary["controller"]["description"]


def test_the_docs_study_api_example_runs_as_written(capsys):
    doc = (SOURCE / "docs" / "python.md").read_text()
    section = doc[doc.index("### The study API from Python"):]
    start = section.index("```python\n") + len("```python\n")
    block = section[start:section.index("\n```", start)]
    assert "smc.study.PreparedProblem" in block
    scope = {"__name__": "docs"}
    exec(compile(block, "docs/python.md", "exec"), scope)
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 3 and all(" completed " in line for line in lines)
