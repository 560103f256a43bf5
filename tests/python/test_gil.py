"""The GIL is released while C++ flies: Python runs in another thread during the call.

No timing: with the switch interval raised out of reach, a thread gives up the GIL only where
it blocks or where C++ releases it. The main thread then runs Python between the worker's
entry into smc.simulate and its return if and only if the call releases the GIL."""
import sys
import threading

import smc

RUN = {"simulation.t_final": 60.0}


def test_python_runs_in_another_thread_while_a_simulation_flies():
    smc.simulate(trajectory=False, **RUN)  # Warm: the plugin is loaded once per process.
    entered = threading.Event()
    returned = threading.Event()

    def fly():
        entered.set()
        smc.simulate(trajectory=False, **RUN)
        returned.set()

    interval = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    try:
        worker = threading.Thread(target=fly)
        worker.start()
        entered.wait()
        turns = 0
        while not returned.is_set():
            turns += 1
            returned.wait(0.001)  # Blocks without the GIL, so the worker can take it back.
        worker.join()
    finally:
        sys.setswitchinterval(interval)
    assert turns > 0, "the main thread never ran while smc.simulate flew: the GIL was held"
