"""No reference leaks: repeated calls keep the process's memory flat and
leave the input arrays' reference counts as they were."""
import gc
import sys

import numpy as np

import layout_embedding as le

from conftest import FISH, SHARED, shared

BUMPY = SHARED / "synthetic" / "bumpy_f5120_canonical_s0"


def rss_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4  # resident pages of 4 KiB


def test_a_hundred_calls_keep_rss_flat():
    base = shared(BUMPY)
    v, f = le.read_mesh(base / "target.obj")
    layout = le.read_mesh(base / "layout_cube.obj")
    landmarks = base / "landmarks_cube.vts"
    results = []
    for _ in range(10):  # warm-up: allocator pools, lazily loaded code
        le.embed(layout, (v, f), landmarks=landmarks, algo="greedy")
    gc.collect()
    before = rss_kib()
    refs = sys.getrefcount(v), sys.getrefcount(f)
    for _ in range(100):
        e = le.embed(layout, (v, f), landmarks=landmarks, algo="greedy")
        results.append(e.cost)
        del e
    gc.collect()
    after = rss_kib()
    assert len(set(results)) == 1
    assert (sys.getrefcount(v), sys.getrefcount(f)) == refs
    assert after <= 1.10 * before, (before, after)


def test_returned_arrays_outlive_the_call_and_own_their_memory():
    e = le.embed(FISH / "fish_layout.obj", FISH / "fish.obj", algo="schreiner")
    vertices = e.vertices
    del e
    gc.collect()
    assert np.isfinite(vertices).all() and vertices.flags.c_contiguous
