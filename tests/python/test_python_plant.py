"""smc.PythonPlant: a plant written in Python flies as the same plant in C++ does, and the
checks of `smc plugins --check` catch a broken one."""
import threading

import numpy as np
import pytest

import smc
from conftest import TEMPLATE, montecarlo_section


class MassSpringDamper(smc.PythonPlant):
    """plugins/template/mass_spring_damper.cc, line by line."""

    def __init__(self):
        self.m, self.k, self.c, self.friction, self.force_max = 1.0, 4.0, 0.4, 0.0, 20.0

    def info(self):
        return smc.PlantInfo(name="mass_spring_damper", version="1.0.0",
                             description="mass-spring-damper driven by a limited force",
                             states=["x", "v"], state_units=["m", "m/s"], inputs=["F"],
                             input_units=["N"], input_min=[-self.force_max],
                             input_max=[self.force_max], linear_model_is_jacobian=True)

    def parameters(self):
        return [smc.Parameter("m", 1.0, "kg", "mass, > 0"),
                smc.Parameter("k", 4.0, "N/m", "spring stiffness, >= 0"),
                smc.Parameter("c", 0.4, "N s/m", "damping, >= 0"),
                smc.Parameter("friction", 0.0, "N",
                              "dry friction force, >= 0 (smoothed over 0.01 m/s); 0 in the "
                              "nominal model, set it under [plant.truth]"),
                smc.Parameter("force_max", 20.0, "N", "force limit, > 0")]

    def configure(self, p):
        if not p["m"] > 0.0:
            raise ValueError("m must be > 0 kg; give e.g. m = 1")
        if p["k"] < 0.0 or p["c"] < 0.0:
            raise ValueError("k and c must be >= 0")
        if not p["friction"] >= 0.0:
            raise ValueError("friction must be >= 0 N")
        self.m, self.k, self.c = p["m"], p["k"], p["c"]
        self.friction, self.force_max = p["friction"], p["force_max"]

    def derivatives(self, t, x, u):
        force = min(max(u[0], -self.force_max), self.force_max)
        drag = self.friction * np.tanh(x[1] / 0.01)
        return np.array([x[1], (-self.k * x[0] - self.c * x[1] - drag + force) / self.m])


EXAMPLE = (TEMPLATE / "example.toml").read_text()


@pytest.fixture
def template_path(monkeypatch, template_plugins):
    monkeypatch.setenv("SMC_PLUGIN_PATH", str(template_plugins))


def test_the_python_plant_flies_as_the_cpp_template_does(template_path):
    for params in ({}, {"m": 2.0, "c": 1.5}):
        cpp = smc.simulate(EXAMPLE, **{"plant.params": params})
        py = smc.simulate(EXAMPLE, plant={"plugin": MassSpringDamper, "params": params})
        assert py.completed and cpp.completed
        assert py.column_names == cpp.column_names
        np.testing.assert_allclose(py.data, cpp.data, rtol=0, atol=1e-9)
        np.testing.assert_allclose(py.design.K, cpp.design.K, rtol=1e-9)
        assert py.metric("max_abs_error.x") == pytest.approx(cpp.metric("max_abs_error.x"),
                                                             abs=1e-9)


# The template's example with a trim and parameters of its own: the mass held at 0.3 m by the
# spring's force k x (issue 30: the Python plant lost [plant.trim] and flew 0.026 rad away).
TRIMMED = EXAMPLE.replace('plugin = "mass_spring_damper"\n', '''plugin = "mass_spring_damper"
[plant.params]
k = 5.0
c = 0.8
[plant.trim]
x = 0.3
''')


@pytest.mark.parametrize("spelling", ["class", "dict"])
def test_a_python_plant_given_for_plant_keeps_the_trim_and_the_params(template_path, spelling):
    assert "[plant.trim]" in TRIMMED and "[plant.params]" in TRIMMED
    cpp = smc.simulate(TRIMMED)
    given = MassSpringDamper if spelling == "class" else {"plugin": MassSpringDamper}
    py = smc.simulate(TRIMMED, plant=given)
    assert py.summary["plant"]["path"] == "python:mass_spring_damper"
    # The trim, from the statics alone: v = 0 and the spring's force k x = 5 * 0.3 N.
    for run in (cpp, py):
        np.testing.assert_allclose(run.design.x_op, [0.3, 0.0], atol=1e-12)
        np.testing.assert_allclose(run.design.u_op, [1.5], rtol=1e-9)
        assert run.summary["plant"]["parameters"]["c"] == 0.8
    assert py.completed and cpp.completed
    np.testing.assert_allclose(py.data, cpp.data, rtol=0, atol=1e-9)
    np.testing.assert_allclose(py.design.K, cpp.design.K, rtol=1e-9)


def test_the_readmes_python_plant_example_runs_as_written(monkeypatch):
    readme = (TEMPLATE.parents[1] / "docs" / "python.md").read_text()
    section = readme[readme.index("### Python plants"):]
    start = section.index("```python\n") + len("```python\n")
    block = section[start:section.index("\n```", start)]
    assert "plant=MassSpringDamper" in block
    monkeypatch.chdir(TEMPLATE.parents[1])  # Its path is relative to the source tree.
    scope = {"np": np, "smc": smc, "__name__": "readme"}
    exec(compile(block, "docs/python.md", "exec"), scope)
    run = scope["run"]
    assert run.completed and run.summary["plant"]["path"] == "python:msd"
    assert run.metric("max_abs_error.x") > 0.4  # The step of 0.5 m from rest, flown.


def test_a_python_plant_without_a_linear_model_designs_on_the_nominal_only(template_path):
    # Its Jacobian is taken on the plant configured with [plant.params] alone: a truth that
    # differs, or a study that varies it, leaves the design as it is, bit for bit.
    nominal = smc.simulate(EXAMPLE, plant={"plugin": MassSpringDamper})
    truth = smc.simulate(EXAMPLE, plant={"plugin": MassSpringDamper,
                                         "truth": {"m": 2.0, "friction": 0.5}})
    assert np.array_equal(truth.design.K, nominal.design.K)
    assert np.array_equal(truth.design.L, nominal.design.L)
    assert not np.array_equal(truth.data, nominal.data)
    # Designing on the heavier plant gives another surface: the check above can fail.
    heavier = smc.simulate(EXAMPLE, plant={"plugin": MassSpringDamper, "params": {"m": 2.0}})
    assert not np.array_equal(heavier.design.L, nominal.design.L)
    config = EXAMPLE + montecarlo_section("plant.params.m", 0.5, 2.0, samples=5, seed=3)
    mc = smc.montecarlo(config, plant={"plugin": MassSpringDamper})
    assert "plant.truth.m" in mc.columns
    assert list(mc.columns["design"]) == ["nominal"] * 5
    assert len(set(mc.columns["design_fingerprint"])) == 1
    redesigned = smc.montecarlo(config.replace("[montecarlo]\n", "[montecarlo]\nredesign = true\n"),
                                plant={"plugin": MassSpringDamper})
    assert len(set(redesigned.columns["design_fingerprint"])) == 5


def test_a_python_plant_is_a_plant_like_a_plugin(template_path):
    py = smc.load_plant(MassSpringDamper, m=2.0)
    cpp = smc.load_plant("mass_spring_damper", m=2.0)
    assert py.info == cpp.info
    assert [(p.name, p.value) for p in py.parameters] == [(p.name, p.value) for p in cpp.parameters]
    np.testing.assert_allclose(py.linear_model().A, cpp.linear_model().A, rtol=1e-7, atol=1e-9)
    x, u = np.array([0.1, -0.2]), np.array([3.0])
    assert np.array_equal(py.derivatives(0.0, x, u), cpp.derivatives(0.0, x, u))
    assert py.check().passed and cpp.check().passed
    assert py.path == "python:mass_spring_damper"


def test_a_python_plant_in_a_study_gives_the_cpp_plants_samples(template_path):
    # threads=2 asked: a study of a Python plant runs on one thread (the GIL serializes it).
    config = EXAMPLE + montecarlo_section("plant.params.k", 2.0, 6.0, samples=6, seed=3)
    py = smc.montecarlo(config, threads=2, plant={"plugin": MassSpringDamper})
    cpp = smc.montecarlo(config, threads=2)
    assert py.columns.keys() == cpp.columns.keys()
    for name, column in cpp.columns.items():  # The sampled k, and every metric it drives.
        if isinstance(column, np.ndarray):
            np.testing.assert_allclose(py.columns[name], column, rtol=1e-9, atol=1e-12,
                                       err_msg=name)
        else:
            assert py.columns[name] == column, name
    assert np.ptp(cpp.columns["effort.F.rms"]) > 0.1  # The samples differ: k reaches the plant.


class WrongSize(MassSpringDamper):
    def info(self):
        i = super().info()
        i.name = "wrong_size"
        return i

    def derivatives(self, t, x, u):
        return np.zeros(3)


class WrongModel(MassSpringDamper):
    def info(self):
        i = super().info()
        i.name = "wrong_model"
        return i

    def linear_model(self):
        return np.array([[0.0, 1.0], [-40.0, -0.4]]), np.array([[0.0], [1.0]])


class Failing(MassSpringDamper):
    def info(self):
        i = super().info()
        i.name = "failing"
        return i

    def derivatives(self, t, x, u):
        if x[0] > 0.3:
            raise RuntimeError("the model broke past x = 0.3")
        return super().derivatives(t, x, u)


def test_the_plugin_check_refuses_a_broken_python_plant():
    with pytest.raises(smc.PluginError, match="derivatives"):
        smc.register_plant(WrongSize)
    with pytest.raises(smc.PluginError, match="linear model") as e:
        smc.register_plant(WrongModel)
    assert "FAIL" in str(e.value)


def test_a_refused_parameter_is_a_plugin_error_with_the_plants_message():
    with pytest.raises(smc.PluginError, match="m must be > 0 kg") as e:
        smc.load_plant(MassSpringDamper, m=-1.0)
    assert e.value.kind == "factory_threw"
    with pytest.raises(smc.InvalidArgument, match="mass"):
        smc.load_plant(MassSpringDamper, mass=1.0)  # Unknown: the nearest name is suggested.


def test_a_python_exception_in_flight_is_a_plant_error_result():
    r = smc.simulate(EXAMPLE, plant={"plugin": Failing})
    assert r.outcome == "plant_error"
    assert "the model broke past x = 0.3" in r.message
    assert 0.0 < r.t_end < 5.0


def test_an_unregistered_reference_names_the_fix():
    with pytest.raises(smc.PluginError, match="register_plant") as e:
        smc.simulate(EXAMPLE, **{"plant.plugin": "python:nothing_here"})
    assert e.value.kind == "not_found"


class Kinds(MassSpringDamper):
    """Parameters of every kind but complex, for the conversions both ways."""

    def info(self):
        i = super().info()
        i.name = "kinds"
        return i

    def parameters(self):
        return super().parameters() + [smc.Parameter("gains", [1.0, 2.0]),
                                       smc.Parameter("weights", np.eye(2)),
                                       smc.Parameter("modes", ["fast", "slow"])]

    def configure(self, p):
        super().configure(p)
        self.seen = p


def test_parameters_of_every_kind_cross_both_ways():
    plant = smc.load_plant(Kinds, gains=np.array([3.0, 4.0]), weights=[[1.0, 0.5], [0.5, 2.0]])
    by_name = {p.name: p for p in plant.parameters}
    assert by_name["gains"].kind == "vector" and by_name["weights"].kind == "matrix"
    assert by_name["modes"].kind == "string_list" and by_name["modes"].value == ["fast", "slow"]
    assert np.array_equal(by_name["gains"].value, [3.0, 4.0])
    assert np.array_equal(by_name["weights"].value, [[1.0, 0.5], [0.5, 2.0]])
    assert np.array_equal(by_name["gains"].default, [1.0, 2.0])
    with pytest.raises(smc.InvalidArgument, match="gains"):
        smc.load_plant(Kinds, gains="fast")  # A string for a vector: the kind is named.


class Stiff(MassSpringDamper):
    """Inherits info(): the same name as MassSpringDamper, another model."""

    def derivatives(self, t, x, u):
        return np.array([x[1], (-40.0 * x[0] - self.c * x[1] + u[0]) / self.m])


def test_a_second_class_may_not_take_a_registered_name():
    smc.register_plant(MassSpringDamper)
    with pytest.raises(smc.PluginError, match="already the plant of class MassSpringDamper") as e:
        smc.register_plant(Stiff)
    assert e.value.kind == "name_taken"
    assert smc.load_plant(MassSpringDamper).linear_model().A[1, 0] == pytest.approx(-4.0)
    assert smc.register_plant(Stiff, name="stiff") == "python:stiff"
    assert smc.load_plant(Stiff).linear_model().A[1, 0] == pytest.approx(-40.0)


def test_a_plant_that_fails_its_checks_stays_unregistered():
    for _ in range(2):  # Refused every time: nothing of the first attempt is kept.
        with pytest.raises(smc.PluginError, match="linear model"):
            smc.register_plant(WrongModel)
    with pytest.raises(smc.PluginError, match="no plant 'python:wrong_model' is registered"):
        smc.load_plant("python:wrong_model")


class ComplexParameter(MassSpringDamper):
    def info(self):
        i = super().info()
        i.name = "complex_parameter"
        return i

    def parameters(self):
        return super().parameters() + [smc.Parameter("poles", [-1 + 1j, -1 - 1j])]


class StringStates(MassSpringDamper):
    def info(self):
        i = super().info()
        i.name, i.states = "string_states", "xv"
        return i


def test_malformed_declarations_are_refused_with_the_fix():
    with pytest.raises(TypeError, match="no complex parameters"):
        smc.register_plant(ComplexParameter)
    with pytest.raises(TypeError, match="states must be a list"):
        smc.register_plant(StringStates)
    with pytest.raises(TypeError, match="subclass of smc.PythonPlant"):
        smc.register_plant(object)


def test_a_scalar_input_is_taken_for_a_one_input_plant():
    plant = smc.load_plant(MassSpringDamper)
    assert np.array_equal(plant.derivatives(0.0, [0.5, 0.0], 1.0),
                          plant.derivatives(0.0, [0.5, 0.0], [1.0]))


class Recording(MassSpringDamper):
    """Notes the threads that call it."""
    threads = set()

    def derivatives(self, t, x, u):
        Recording.threads.add(threading.current_thread().name)
        return super().derivatives(t, x, u)


def test_a_python_plant_flies_on_the_studies_worker_threads(template_path):
    # The base plant is the C++ one, so the grid runs on two threads, and the variant that
    # swaps in the Python plant is flown by C++ worker threads that take the GIL.
    reference = smc.register_plant(Recording, name="recording")
    Recording.threads.clear()
    grid = EXAMPLE + f"""
[compare]
rank_by = "max_abs_error.x"
[[compare.plant]]
name = "cpp"
[[compare.plant]]
name = "python"
set = {{ "plant.plugin" = "{reference}" }}
[[compare.scenario]]
name = "nominal"
[[compare.scenario]]
name = "soft"
set = {{ "plant.params.k" = 2.0 }}
[[compare.scenario]]
name = "stiff"
set = {{ "plant.params.k" = 6.0 }}
"""
    c = smc.compare(grid, threads=2)
    rows = {(r["variant"], r["scenario"]): r for r in c.json["rows"]}
    for scenario in ("nominal", "soft", "stiff"):
        cpp, py = rows[("cpp", scenario)], rows[("python", scenario)]
        # The scenarios vary the truth under the nominal design: the twins agree on the verdict.
        assert cpp["status"] == py["status"] and py["outcome"] == "completed"
        assert cpp["design_fingerprint"] == rows[("cpp", "nominal")]["design_fingerprint"]
        close(py["metrics"], cpp["metrics"])
    assert rows[("cpp", "soft")]["metrics"] != rows[("cpp", "stiff")]["metrics"]
    # Called from threads Python did not start (threading names them Dummy-n).
    assert any(name.startswith("Dummy") for name in Recording.threads), Recording.threads


def close(a, b):
    """Nested metric dicts equal, numbers to 1e-9 relative."""
    if isinstance(a, dict):
        assert a.keys() == b.keys()
        for k in a:
            close(a[k], b[k])
    elif isinstance(a, float) and isinstance(b, float):
        assert a == pytest.approx(b, rel=1e-9, abs=1e-12)
    else:
        assert a == b


class Interrupted(MassSpringDamper):
    """Ctrl-C arrives while its code runs, past x = 0.3."""

    def info(self):
        i = super().info()
        i.name = "interrupted"
        return i

    def derivatives(self, t, x, u):
        if x[0] > 0.3:
            raise KeyboardInterrupt
        return super().derivatives(t, x, u)


def test_ctrl_c_inside_a_python_plant_ends_the_flight_and_reaches_python():
    with pytest.raises(KeyboardInterrupt):
        smc.simulate(EXAMPLE, plant={"plugin": Interrupted})
        for _ in range(1000):  # The re-armed interrupt is raised at Python's next check.
            pass


def test_classes_made_by_a_factory_are_distinct_plants():
    def make(k):
        class Made(MassSpringDamper):
            def info(self):
                i = super().info()
                i.name = "made"
                return i

            def configure(self, p):
                super().configure(p)
                self.k = k
        return Made

    smc.register_plant(make(4.0))
    with pytest.raises(smc.PluginError) as e:
        smc.register_plant(make(9.0))
    assert e.value.kind == "name_taken"
