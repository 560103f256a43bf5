#!/usr/bin/python3
"""What a Python plant costs per call: the plugin template's example (mass-spring-damper,
5 s at 1 ms, RK4) flown with the C++ plugin and with the same plant written in Python
(smc.PythonPlant, as tests/python/test_python_plant.py has it). Python plants take the
simulator's generic RK4 (four derivatives() calls a step) and one actual_inputs() call an
instant; the difference of the two runs, divided by the calls counted, is the overhead of one
call, of which the bare Python call of derivatives() (timed alone) is the interpreter's share.

    PYTHONPATH=build/python SMC_PLUGIN_PATH=build/tests/python/plugins \\
        python3 benchmarks/python_plant_overhead.py [repetitions]

Prints times; asserts nothing about them.
"""
import os
import pathlib
import sys
import time

import numpy as np

import smc

SOURCE = pathlib.Path(__file__).resolve().parents[1]
EXAMPLE = (SOURCE / "plugins" / "template" / "example.toml").read_text()
CALLS = {"derivatives": 0}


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
                smc.Parameter("friction", 0.0, "N", "dry friction force, >= 0"),
                smc.Parameter("force_max", 20.0, "N", "force limit, > 0")]

    def configure(self, p):
        self.m, self.k, self.c = p["m"], p["k"], p["c"]
        self.friction, self.force_max = p["friction"], p["force_max"]

    def derivatives(self, t, x, u):
        CALLS["derivatives"] += 1
        force = min(max(u[0], -self.force_max), self.force_max)
        drag = self.friction * np.tanh(x[1] / 0.01)
        return np.array([x[1], (-self.k * x[0] - self.c * x[1] - drag + force) / self.m])


def best_of(repetitions, fly):
    times = []
    for _ in range(repetitions):
        start = time.perf_counter()
        result = fly()
        times.append(time.perf_counter() - start)
        assert result.completed
    return min(times), result


def main():
    repetitions = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    if not os.environ.get("SMC_PLUGIN_PATH"):
        sys.exit("set SMC_PLUGIN_PATH to the folder of the built template plugin "
                 "(build/tests/python/plugins)")
    cpp_s, cpp = best_of(repetitions, lambda: smc.simulate(EXAMPLE))
    CALLS["derivatives"] = 0
    py_s, py = best_of(1, lambda: smc.simulate(EXAMPLE, plant={"plugin": MassSpringDamper}))
    calls = CALLS["derivatives"]  # One flight's, counted on the first.
    py_s, py = best_of(repetitions,
                       lambda: smc.simulate(EXAMPLE, plant={"plugin": MassSpringDamper}))
    instants = py.data.shape[0]
    assert np.max(np.abs(py.data - cpp.data)) < 1e-9
    plant = MassSpringDamper()
    x, u = np.array([0.1, 0.2]), np.array([1.0])
    bare = float("inf")
    for _ in range(repetitions):
        start = time.perf_counter()
        for _ in range(calls):
            plant.derivatives(0.0, x, u)
        bare = min(bare, (time.perf_counter() - start) / calls)
    per_call = (py_s - cpp_s) / (calls + instants)
    print(f"C++ plugin: {cpp_s * 1e3:.2f} ms; Python plant: {py_s * 1e3:.1f} ms "
          f"({py_s / cpp_s:.0f}x) for {calls} derivatives() and {instants} actual_inputs() calls")
    print(f"per call through smc.PythonPlant: {per_call * 1e6:.2f} us, of which the bare Python "
          f"call of derivatives(): {bare * 1e6:.2f} us (the binding's share: "
          f"{(per_call - bare) * 1e6:.2f} us)")


if __name__ == "__main__":
    main()
