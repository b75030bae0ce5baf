"""No leak over 10^4 calls: the resident set stays put (results, exceptions, arrays)."""
import os

import numpy as np
import pytest

import hybridgait


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


@pytest.mark.skipif(not os.path.exists("/proc/self/statm"), reason="needs /proc")
def test_rss_stable_over_ten_thousand_calls():
    ball = hybridgait.model("bouncing_ball")
    x = np.array([0.0, 3.0])  # on the section (h = 0), going up

    def calls(n):
        for k in range(n):
            ball.stride_map(x)
            if k % 4 == 0:
                hybridgait.simulate("bouncing_ball")
            if k % 8 == 0:
                try:
                    ball.stride_map(np.array([np.nan, 0.0]))
                except hybridgait.InvalidArgumentError:
                    pass
            if k % 16 == 0:
                try:
                    hybridgait.simulate("bouncing_ball", set={"e": 2.0})
                except hybridgait.InvalidArgumentError:
                    pass

    calls(1000)  # warm up: allocator arenas, caches
    before = rss_bytes()
    calls(10000)
    growth = rss_bytes() - before
    # A leak of 100 bytes per call would be 1 MB; noise of the allocators is well below that.
    assert growth < 1.5e6, f"RSS grew by {growth / 1e6:.2f} MB over 10^4 calls"
