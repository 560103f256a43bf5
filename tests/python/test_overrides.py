"""Keyword overrides: a dict merges into its table (the CLI's dotted --set of each key), a value
that would drop a table is refused, smc.replace() replaces one whole; and the keywords the
functions share are taken or refused with the reason, never read as configuration keys."""
import inspect
import json

import numpy as np
import pytest

import smc
from conftest import EXAMPLES, TEMPLATE

EXAMPLE2 = EXAMPLES / "example2.toml"
MONTECARLO = EXAMPLES / "montecarlo_example2.toml"

# [plant] with params and a trim; the plugin is the template's C++ plant.
TRIMMED = (TEMPLATE / "example.toml").read_text().replace(
    'plugin = "mass_spring_damper"\n',
    'plugin = "mass_spring_damper"\n[plant.params]\nk = 5.0\nc = 0.8\n[plant.trim]\nx = 0.3\n')


@pytest.fixture
def template_path(monkeypatch, template_plugins):
    monkeypatch.setenv("SMC_PLUGIN_PATH", str(template_plugins))


def config_of(result):
    return result.json["config"]


def test_a_dict_merges_into_its_table_as_the_dotted_sets_do(run_cli):
    merged = smc.design(EXAMPLE2, reaching={"rho": 4.5, "lambda": [-0.5] * 2})
    cli = json.loads(run_cli("design", EXAMPLE2, "--set", "reaching.rho=4.5", "--set",
                             "reaching.lambda=[-0.5, -0.5]", "--json").stdout)
    assert config_of(merged) == cli["config"]
    # The keys not named are kept: the file's [reaching] law and nonlinear_on.
    original = smc.design(EXAMPLE2)
    for key, value in config_of(original)["reaching"].items():
        if key not in ("rho", "lambda"):
            assert config_of(merged)["reaching"][key] == value


def test_a_nested_dict_keeps_the_sub_tables_it_does_not_name(template_path):
    d = smc.design(TRIMMED, plant={"params": {"m": 2.0}})
    plant = config_of(d)["plant"]
    assert plant["params"] == {"k": 5.0, "c": 0.8, "m": 2.0}
    assert plant["trim"] == {"x": 0.3}
    assert plant["plugin"] == "mass_spring_damper"
    np.testing.assert_allclose(d.u_op, [1.5], rtol=1e-9)  # k x: the trim still acts.


def test_none_inside_a_dict_removes_the_key(template_path):
    d = smc.design(TRIMMED, plant={"trim": None, "params": {"c": None}})
    plant = config_of(d)["plant"]
    assert "trim" not in plant and plant["params"] == {"k": 5.0}
    np.testing.assert_allclose(d.x_op, [0.0, 0.0])  # The plant's own operating point.
    with pytest.raises(smc.UnknownKeyError, match="trimm"):
        smc.design(TRIMMED, plant={"trimm": None})


def test_an_empty_dict_makes_the_table_and_keeps_one_that_is_there(template_path):
    assert config_of(smc.design(TRIMMED, plant={"trim": {}}))["plant"]["trim"] == {"x": 0.3}
    assert config_of(smc.design(TRIMMED, plant={"truth": {}}))["plant"]["truth"] == {}


@pytest.mark.parametrize("key, value", [("plant", "mass_spring_damper"), ("plant.trim", 0.3),
                                        ("plant__params", [1.0, 2.0])])
def test_a_value_that_would_drop_a_table_is_refused(template_path, key, value):
    with pytest.raises(smc.ConfigError, match="is a table .* would replace it and drop them") as e:
        smc.design(TRIMMED, **{key: value})
    assert "smc.replace" in str(e.value) and "merge" in str(e.value)


def test_the_refusal_names_the_tables_keys_and_the_python_plant_form(template_path):
    with pytest.raises(smc.ConfigError) as e:
        smc.design(TRIMMED, plant="mass_spring_damper")
    message = str(e.value)
    assert "keyword argument plant: [plant] is a table (params, plugin, trim)" in message
    assert "plant__plugin=" in message and "plant=MyPlant" in message


def test_replace_replaces_the_table_whole_as_unset_and_set_do(run_cli):
    law = {"law": "super_twisting", "k1": 2.0, "k2": 1.0}
    d = smc.design(EXAMPLE2, reaching=smc.replace(law))
    cli = json.loads(run_cli("design", EXAMPLE2, "--unset", "reaching", "--set",
                             "reaching={law = 'super_twisting', k1 = 2.0, k2 = 1.0}",
                             "--json").stdout)
    assert config_of(d)["reaching"] == law == cli["config"]["reaching"]
    assert d.reaching_law == "super_twisting"
    # The same as a merge that removes the old law's keys by name.
    removed = smc.design(EXAMPLE2, reaching={**law, "lambda": None, "rho": None})
    assert config_of(removed)["reaching"] == {**law, **{
        k: v for k, v in config_of(smc.design(EXAMPLE2))["reaching"].items()
        if k not in ("law", "lambda", "rho")}}
    with pytest.raises(TypeError, match="takes a dict"):
        smc.replace([1.0])


def test_a_merge_that_leaves_the_old_laws_keys_says_how_to_drop_them():
    with pytest.raises(smc.UnknownKeyError, match=r'\*\*\{"reaching.lambda": None\}.*replace'):
        smc.design(EXAMPLE2, reaching={"law": "super_twisting", "k1": 2.0, "k2": 1.0})


def test_a_key_given_twice_is_refused(template_path):
    with pytest.raises(smc.ConfigError, match="both set plant.plugin"):
        smc.design(TRIMMED, **{"plant.plugin": "a", "plant__plugin": "b"})
    with pytest.raises(smc.ConfigError, match="plant.params.m is given twice"):
        smc.design(TRIMMED, plant={"params": {"m": 1.0}}, **{"plant.params.m": 2.0})
    with pytest.raises(smc.ConfigError, match="plant.params.m is inside plant.params"):
        smc.design(TRIMMED, plant__params=smc.replace({"k": 1.0}), **{"plant.params.m": 2.0})


# Each function's own keywords, from its signature; every other common one is refused with a
# reason (a sentence after "takes no <name>=: "), not taken for a configuration key.
FUNCTIONS = {"design": smc.design, "simulate": smc.simulate, "tune": smc.tune,
             "compare": smc.compare, "montecarlo": smc.montecarlo}
COMMON = ("out", "force", "threads", "seed", "samples", "resume", "degrees", "trajectory")


def test_every_function_takes_or_refuses_each_common_keyword(tmp_path):
    taken = {name: set(inspect.signature(f).parameters) for name, f in FUNCTIONS.items()}
    # What the commands take (docs/commands.md), and simulate's trajectory flag.
    assert taken["simulate"] >= {"out", "force", "degrees", "trajectory"}
    assert taken["tune"] >= {"out", "force", "threads", "seed"}
    assert taken["compare"] >= {"out", "force", "threads"}
    assert taken["montecarlo"] >= {"out", "force", "threads", "seed", "samples", "resume"}
    values = {"out": str(tmp_path / "never"), "force": True, "threads": 2, "seed": 3,
              "samples": 4, "resume": True, "degrees": True, "trajectory": False}
    for name, function in FUNCTIONS.items():
        for keyword in COMMON:
            if keyword in taken[name]:
                continue
            with pytest.raises(smc.InvalidArgument,
                               match=rf"^{name}\(\) takes no {keyword}=: \w.{{20,}}") as e:
                function(EXAMPLE2, **{keyword: values[keyword]})
            assert "unknown key" not in str(e.value)
    assert not (tmp_path / "never").exists()


@pytest.mark.parametrize("name, keyword", [("simulate", "force"), ("simulate", "degrees"),
                                           ("tune", "force"), ("compare", "force"),
                                           ("montecarlo", "force"), ("montecarlo", "resume")])
def test_a_flag_of_the_output_folder_without_one_is_refused(name, keyword):
    with pytest.raises(smc.InvalidArgument, match=rf"{keyword}=True acts on the out= folder"):
        FUNCTIONS[name](MONTECARLO, **{keyword: True})
    with pytest.raises(smc.InvalidArgument, match=rf"{keyword} must be True or False"):
        FUNCTIONS[name](MONTECARLO, **{keyword: "yes"})


def test_montecarlo_refuses_force_and_resume_together(tmp_path):
    with pytest.raises(smc.InvalidArgument, match="give one"):
        smc.montecarlo(MONTECARLO, out=tmp_path / "mc", force=True, resume=True)
    assert not (tmp_path / "mc").exists()


def test_threads_is_taken_by_the_studies_with_the_same_results():
    one = smc.montecarlo(MONTECARLO, samples=4, seed=2, threads=1)
    two = smc.montecarlo(MONTECARLO, samples=4, seed=2, threads=2)
    np.testing.assert_array_equal(one.columns["max_abs_error.h"], two.columns["max_abs_error.h"])


def test_load_plant_takes_plant_parameters_only():
    # Its keywords are the plant's parameters: a study keyword is an unknown parameter.
    with pytest.raises(smc.InvalidArgument, match="threads"):
        smc.load_plant("aircraft_longitudinal", threads=2)
    with pytest.raises(TypeError):
        smc.register_plant(smc.PythonPlant, threads=2)
