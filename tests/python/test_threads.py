"""The GIL is released during numerical calls: Python runs while C++ computes, and two threads
finish about in the time of one on two cores."""
import hashlib
import os
import sys
import threading
import time

import pytest

import hybridgait


def simulate(strides):
    hybridgait.simulate("simplest_walker", strides=strides)


def strides_for(seconds):
    t0 = time.perf_counter()
    simulate(200)
    per_stride = (time.perf_counter() - t0) / 200
    return max(200, int(seconds / per_stride))


def test_python_runs_while_a_call_computes():
    # Not a timing test: a pure-Python thread counts while the other thread is inside one long C++
    # call. Holding the GIL, the call would leave it at most a switch interval (5 ms) of ~0.5 s.
    # (The counter thread starts first and holds the GIL only between its own bytecodes.)
    strides = strides_for(0.5)
    inside = threading.Event()
    done = threading.Event()
    count = [0, 0]  # iterations before / during the call

    def counter():
        while not done.is_set():
            count[1 if inside.is_set() else 0] += 1

    t = threading.Thread(target=counter)
    t.start()
    time.sleep(0.1)
    before = count[0]
    inside.set()
    t0 = time.perf_counter()
    simulate(strides)
    during_s = time.perf_counter() - t0
    done.set()
    t.join()
    rate = before / 0.1  # iterations per second alone (roughly)
    # Had the call held the GIL, the counter would have run one switch interval at most; released,
    # it runs through the call (on a loaded machine at a fraction of its speed alone).
    held_bound = rate * sys.getswitchinterval()
    assert count[1] > max(4 * held_bound, 0.04 * rate * during_s), (count, rate, during_s)


def ratio_two_to_one(work):
    """Wall time of work() in two threads at once over work() alone."""
    t0 = time.perf_counter()
    work()
    one = time.perf_counter() - t0
    threads = [threading.Thread(target=work) for _ in range(2)]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return (time.perf_counter() - t0) / one


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="needs two cores")
def test_two_threads_take_about_the_time_of_one():
    # The control is hashing, which releases the GIL: it shows whether the machine gives this
    # process two cores right now (a shared machine under load may not; then the test is skipped).
    data = b"x" * (4 << 20)
    t0 = time.perf_counter()
    hashlib.sha256(data).digest()
    hashes = max(1, int(0.4 / (time.perf_counter() - t0)))

    def control():
        for _ in range(hashes):
            hashlib.sha256(data).digest()

    strides = strides_for(0.4)
    results = []
    for _ in range(3):
        c = ratio_two_to_one(control)
        # Above 1.3 the machine is shared too much to tell: a run under load gave c = 1.42 and
        # r = 1.81, between released (about c) and held (about 2).
        if c > 1.3:
            results.append(("busy", c))
            continue
        r = ratio_two_to_one(lambda: simulate(strides))
        results.append((r, c))
        if r < max(1.6, c + 0.3):
            return
    if all(isinstance(r, str) for r, _ in results):
        pytest.skip(f"the machine runs two threads no faster than one now (control ratios "
                    f"{[round(c, 2) for _, c in results]})")
    pytest.fail(f"two threads took (ratio, control ratio) {results} x the time of one "
                "(2x: the GIL was held)")
