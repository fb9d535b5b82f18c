"""Stopping branch-and-bound from Python: a progress callback that raises,
and Ctrl-C (SIGINT), return the best embedding so far with its bounds, or,
when there is none yet, say so."""
import math
import os
import signal
import threading

import numpy as np
import pytest

import layout_embedding as le

from conftest import FISH

# The fish's gap, with landmarks at the control mesh's own vertices (not
# their limit points, where the greedy start is already within 0.1%), takes
# many seconds to close, so every stop below comes before the search ends
# on its own.
FISH_ARGS = (FISH / "fish_layout.obj", FISH / "fish.obj")


def raise_at_first_call(calls):
    def progress(state):
        calls.append(state)
        raise RuntimeError("enough")
    return progress


def check_complete_stop(e, what):
    assert e.interrupted is not None and what in e.interrupted
    assert e.complete and e.reason == ""
    assert not e.proven
    # A whole embedding: every layout edge has a path, and its bounds bracket it.
    assert all(len(p.vertex_ids) >= 2 for p in e.paths)
    lengths = [np.linalg.norm(np.diff(p.points, axis=0), axis=1).sum() for p in e.paths]
    assert sum(lengths) == pytest.approx(e.cost, rel=1e-9)
    assert e.lower_bound <= e.cost


def test_a_raising_progress_callback_returns_the_greedy_incumbent():
    calls = []
    e = le.embed(*FISH_ARGS, snap="vertices", progress=raise_at_first_call(calls), progress_interval=0.0, threads=1)
    assert len(calls) == 1  # asked once, never again after it raised
    assert set(calls[0]) == {"elapsed_s", "upper_bound", "lower_bound", "gap", "nodes", "queue_size"}
    assert calls[0]["lower_bound"] <= calls[0]["upper_bound"]
    check_complete_stop(e, "RuntimeError")
    # Nothing is expanded after the callback raised: the result is the
    # incumbent it was told about.
    assert e.cost == pytest.approx(calls[0]["upper_bound"], rel=1e-12)


def test_a_stop_before_any_incumbent_says_there_is_no_embedding():
    # Without the greedy start the first batch of states completes no
    # embedding on the fish, so the callback sees no upper bound yet.
    calls = []
    e = le.embed(*FISH_ARGS, snap="vertices", progress=raise_at_first_call(calls), progress_interval=0.0, threads=1,
                 greedy_init=False)
    assert len(calls) == 1 and math.isinf(calls[0]["upper_bound"])
    assert "RuntimeError" in e.interrupted
    assert not e.complete and not e.proven
    assert e.reason == "no complete embedding found before the interrupt"  # embed's error line


def test_progress_reports_the_bounds():
    states = []
    le.embed(*FISH_ARGS, snap="vertices", progress=states.append, progress_interval=0.0, threads=1, time_limit=2)
    assert len(states) >= 2
    ub = [s["upper_bound"] for s in states]
    lb = [s["lower_bound"] for s in states]
    assert ub == sorted(ub, reverse=True)  # the incumbent only improves
    assert all(l <= u for l, u in zip(lb, ub))
    nodes = [s["nodes"] for s in states]
    assert nodes == sorted(nodes) and nodes[-1] > nodes[0]


def test_ctrl_c_stops_the_search_and_returns():
    searching = threading.Event()
    inside = [True]

    def on_sigint(signum, frame):
        # Only while embed runs: a signal that came late must not end pytest.
        if inside[0]:
            raise KeyboardInterrupt

    def progress(state):
        searching.set()

    previous = signal.signal(signal.SIGINT, on_sigint)
    sender = threading.Thread(target=lambda: searching.wait(60) and os.kill(os.getpid(), signal.SIGINT))
    sender.start()
    try:
        e = le.embed(*FISH_ARGS, snap="vertices", threads=1, time_limit=60,
                     progress=progress, progress_interval=0.0)
    finally:
        inside[0] = False
        searching.set()
        sender.join()
        signal.signal(signal.SIGINT, previous)
    # The signal comes once branch-and-bound reports, after the greedy start.
    check_complete_stop(e, "KeyboardInterrupt")
