"""The GIL is released while C++ designs and flies: two threads at once take less than 1.5x
one (run alone by CTest: RUN_SERIAL)."""
import threading
import time

import smc

RUN = {"simulation.t_final": 60.0}


def fly():
    for _ in range(4):  # About 0.1 s of C++ per call of fly() on a 2020s core.
        smc.simulate(trajectory=False, **RUN)


def one_then_two():
    start = time.perf_counter()
    fly()
    one = time.perf_counter() - start
    threads = [threading.Thread(target=fly) for _ in range(2)]
    start = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return one, time.perf_counter() - start


def test_two_threads_simulating_take_less_than_one_and_a_half_times_one():
    fly()  # Warm: the plugin is loaded once per process.
    # Best of three rounds: the machine is shared. With the GIL held the ratio would be 2.
    ratios = []
    for _ in range(3):
        one, two = one_then_two()
        ratios.append(two / one)
        if ratios[-1] < 1.5:
            break
    assert min(ratios) < 1.5, f"two threads took {ratios} times one"
