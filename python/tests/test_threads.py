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


def test_two_threads_give_the_sequential_results():
    planner = graspga.Planner(seed=7, **OPTIONS)
    inputs = [os.path.join(GLASS, "depth.png"), os.path.join(MIXED, "depth.png")]
    t0 = time.perf_counter()
    sequential = [planner.plan(p) for p in inputs]
    t_sequential = time.perf_counter() - t0
    parallel, t_parallel = plan_in_threads(planner, inputs)
    for a, b in zip(sequential, parallel):
        assert comparable(a.as_dict()) == comparable(b.as_dict())
    # Two single-threaded plans on 2 cores take about the time of the longer one (0.67-0.71
    # of the sum on an idle 2-core machine, 2026-12-22), but a time is not a test: under
    # ctest -j2 beside other tests it is whatever the machine has left. That the GIL is
    # released is checked by the next test; here only the results.
    print("sequential {:.2f} s, two threads {:.2f} s, ratio {:.2f}".format(t_sequential, t_parallel,
                                                                           t_parallel / t_sequential))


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
    # About one tick a millisecond when the GIL is free (fewer on a loaded machine, whose
    # threads wake late); a held GIL gives a handful over the whole plan.
    assert ticks[0] > 0.05 * seconds * 1000, (ticks[0], seconds)
