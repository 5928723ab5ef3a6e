"""prepare() and run() release the GIL: Python threads go on while the engine runs."""
import threading
import time

import pytest

import ratchet
from conftest import tiny_scene


def test_a_python_thread_runs_while_the_engine_runs():
    sim = ratchet.Simulation(tiny_scene(loading__t0=2000.0))
    sim.prepare()
    ticks = []
    stop = threading.Event()

    def counter():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)
    t = threading.Thread(target=counter)
    t.start()
    time.sleep(0.02)
    start = time.perf_counter()
    sim.run(10)
    end = time.perf_counter()
    stop.set()
    t.join()
    inside = [x for x in ticks if start < x < end]
    assert end - start > 0.1, "the run is too short to tell"
    # with the GIL held, the thread could not run at all between start and end
    assert len(inside) > 0.2 * (end - start) / 0.001, (len(inside), end - start)


def test_a_second_thread_gets_an_error_not_a_race():
    sim = ratchet.Simulation(tiny_scene(loading__t0=2000.0))
    sim.prepare()
    errors = []
    t = threading.Thread(target=lambda: sim.run(3))
    t.start()
    deadline = time.time() + 5
    while not errors and t.is_alive() and time.time() < deadline:
        try:
            sim.state()
        except RuntimeError as e:
            errors.append(str(e))
        time.sleep(0.005)
    t.join()
    assert errors and "busy in another thread" in errors[0]
    assert sim.cycle == 3
