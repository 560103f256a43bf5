#!/usr/bin/python3
"""What a Python plant costs per call: the plugin template's example (mass-spring-damper,
5 s at 1 ms, RK4) flown with the C++ plugin and with the same plant written in Python
(smc.PythonPlant: the class of tests/python/test_python_plant.py, imported from it). Python
plants take the simulator's generic RK4 (four derivatives() calls a step) and one
actual_inputs() call an instant; the difference of the two runs, divided by the calls counted,
is the overhead of one call, of which the bare Python call of derivatives() (timed alone) is
the interpreter's share.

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


# The suite's plant (its module needs pytest, which scripts/setup.sh installs).
sys.path.insert(0, str(SOURCE / "tests" / "python"))
from test_python_plant import MassSpringDamper  # noqa: E402


class Counted(MassSpringDamper):
    """The same plant, counting its derivatives() calls: flown once, for the count only."""

    def derivatives(self, t, x, u):
        CALLS["derivatives"] += 1
        return super().derivatives(t, x, u)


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
    counted = smc.register_plant(Counted, name="mass_spring_damper_counted")
    best_of(1, lambda: smc.simulate(EXAMPLE, plant={"plugin": counted}))
    calls = CALLS["derivatives"]  # One flight's; the timed flights below do not count.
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
