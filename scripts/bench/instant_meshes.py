#!/usr/bin/env python3
"""Instant Meshes (pyinstantmeshes, pure quad) on a target at about a given
quad count, for the side-by-side comparison of scripts/compare-quads.sh.
Benchmark only: never a dependency of the project.

usage: instant_meshes.py TARGET.obj QUAD_COUNT OUT.obj  -> prints seconds (of the last run)
"""
import os
import sys
import time

import pyinstantmeshes

target, count, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]


def quads(path):
    with open(path) as f:
        return sum(1 for line in f if line.startswith("f "))


def remesh(face_goal):
    # Instant Meshes talks on stdout; keep ours for the result.
    saved = os.dup(1)
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
        try:
            start = time.perf_counter()
            pyinstantmeshes.remesh_file(target, out, target_face_count=max(1, face_goal), pure_quad=True,
                                        deterministic=True)
            return time.perf_counter() - start
        finally:
            os.dup2(saved, 1)
            os.close(saved)


# Pure-quad output subdivides every face of its goal into four; one
# correction of the goal by the count obtained brings it within a few percent.
goal = count // 4
seconds = remesh(goal)
got = quads(out)
if got and abs(got - count) > 0.05 * count:
    seconds = remesh(round(goal * count / got))
print("%.3f" % seconds)
