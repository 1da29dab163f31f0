"""Plans from two Python threads at once: both right, side by side (the GIL is released)."""
import os
import threading
import time

import graspga
from conftest import GLASS, MIXED, comparable

OPTIONS = dict(evaluations=12000, threads=1)


def plan_in_threads(planner, inputs):
    results, errors = [None] * len(inputs), []

    def work(k):
        try:
            results[k] = planner.plan(inputs[k])
        except Exception as e:  # reported below, not lost in the thread
            errors.append(e)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(len(inputs))]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    return results, time.perf_counter() - t0


def test_two_threads_give_the_sequential_results_in_about_the_time_of_one():
    planner = graspga.Planner(seed=7, **OPTIONS)
    inputs = [os.path.join(GLASS, "depth.png"), os.path.join(MIXED, "depth.png")]
    t0 = time.perf_counter()
    sequential = [planner.plan(p) for p in inputs]
    t_sequential = time.perf_counter() - t0
    parallel, t_parallel = plan_in_threads(planner, inputs)
    for a, b in zip(sequential, parallel):
        assert comparable(a.as_dict()) == comparable(b.as_dict())
    # Two single-threaded plans on 2 cores: about the time of the longer one, not the sum
    # (ideal 0.5-0.6 of it; held loosely, the machine is shared).
    print("sequential {:.2f} s, two threads {:.2f} s, ratio {:.2f}".format(t_sequential, t_parallel,
                                                                           t_parallel / t_sequential))
    if (os.cpu_count() or 1) >= 2:
        assert t_parallel < 0.85 * t_sequential


def test_python_runs_while_a_plan_runs():
    """With the GIL held through a plan, another Python thread would not run at all."""
    planner = graspga.Planner(seed=8, **OPTIONS)
    done = threading.Event()
    ticks = [0]

    def count():
        while not done.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    t0 = time.perf_counter()
    planner.plan(os.path.join(GLASS, "depth.png"))
    seconds = time.perf_counter() - t0
    done.set()
    counter.join()
    # About one tick a millisecond when the GIL is free; a held GIL gives a handful.
    assert ticks[0] > 0.3 * seconds * 1000, (ticks[0], seconds)
