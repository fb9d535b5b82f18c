#!/usr/bin/env python3
"""Landmarks for make-layout templates in scripts/compare-quads.sh: K
vertices by farthest-point sampling (Euclidean), starting from the vertex
farthest from the centroid. Benchmark only.

usage: farthest_points.py MESH K LANDMARKS.txt   (MESH: anything trimesh reads)
"""
import sys

import numpy as np
import trimesh

mesh_path, count, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
# process=False keeps the file's vertex order, which the landmark file indexes;
# an OBJ with texture coordinates would be split at its seams, so its
# vertices are read from the `v` lines themselves.
if mesh_path.lower().endswith(".obj"):
    with open(mesh_path) as f:
        points = np.array([[float(x) for x in line.split()[1:4]] for line in f if line.startswith("v ")])
else:
    points = np.asarray(trimesh.load(mesh_path, process=False, force="mesh").vertices)
chosen = [int(np.argmax(np.linalg.norm(points - points.mean(axis=0), axis=1)))]
distance = np.linalg.norm(points - points[chosen[0]], axis=1)
while len(chosen) < count:
    chosen.append(int(np.argmax(distance)))
    distance = np.minimum(distance, np.linalg.norm(points - points[chosen[-1]], axis=1))
with open(out, "w") as f:
    f.write("\n".join(map(str, chosen)) + "\n")
