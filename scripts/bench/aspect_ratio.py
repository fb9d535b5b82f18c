#!/usr/bin/env python3
"""Aspect ratios of a quad mesh's quads, independent of the library: per quad,
the longer over the shorter of its two pairs of opposite edges (each pair's
lengths summed). A rhombus scores 1 (the scaled Jacobian sees its shear), a
3 x 1 rectangle 3 (the scaled Jacobian scores it 1).

usage: aspect_ratio.py QUADS.obj   -> "median p90"
"""
import sys

import numpy as np


def quads_of(path):
    points, quads = [], []
    with open(path) as f:
        for line in f:
            s = line.split()
            if not s:
                continue
            if s[0] == "v":
                points.append([float(x) for x in s[1:4]])
            elif s[0] == "f" and len(s) == 5:
                quads.append([int(x.split("/")[0]) - 1 for x in s[1:]])
    return np.array(points), np.array(quads, dtype=int)


def main():
    points, quads = quads_of(sys.argv[1])
    corners = points[quads]
    edge = [np.linalg.norm(corners[:, (k + 1) % 4] - corners[:, k], axis=1) for k in range(4)]
    pairs = np.stack([edge[0] + edge[2], edge[1] + edge[3]])
    shorter, longer = pairs.min(axis=0), pairs.max(axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(shorter > 0, longer / shorter, np.inf)
    # nearest rank, as quadmesh's report.json
    print("%.2f %.2f" % tuple(np.percentile(ratio, [50, 90], method="inverted_cdf")))


if __name__ == "__main__":
    main()
