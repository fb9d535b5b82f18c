#!/usr/bin/env python3
"""Writes a quad layout for a hand: palm, five fingers, wrist (79 quads).

Usage: make_hand_layout.py HAND.obj TIPS.pinned LAYOUT.obj [LANDMARKS.txt]

TIPS holds five target vertex ids, the fingertips from little finger to thumb
(one per line, or `lk <id>`). The hand must be open and roughly flat, with the
wrist cut off (a closed mesh). Needs numpy and scipy.

The layout is built on the hand's own frame (thickness = the principal axis
of least extent, "up" = from the centroid to the four fingers' tips):

- the palm is a box: a 4 x 3 grid of quads in front and at the back, whose
  top row runs through the finger bases and whose bottom row is the wrist's
  rim, three quads down the little finger's side, and the wrist cap (4 quads);
- each finger is a tube of two rings of four quads, closed by one quad over
  the tip; its base ring is the palm's top row between two webs (the lowest
  point of the shortest path between neighbouring fingertips);
- the thumb is the same tube on the index side of the palm, in place of the
  middle one of that side's three quads.

Every layout vertex is a target vertex (its position is written exactly, so
quadmesh snaps it to itself); LANDMARKS, if given, lists them as ids.
"""
import sys

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra


def read_obj(path):
    vertices, faces = [], []
    with open(path) as f:
        for line in f:
            s = line.split()
            if not s:
                continue
            if s[0] == "v":
                vertices.append([float(x) for x in s[1:4]])
            elif s[0] == "f":
                faces.append([int(x.split("/")[0]) - 1 for x in s[1:]])
    return np.array(vertices), np.array(faces)


def read_ids(path):
    with open(path) as f:
        return [int(line.split()[-1]) for line in f if line.strip()]


class Hand:
    def __init__(self, vertices, faces, tips):
        self.V, self.F, self.tips = vertices, faces, tips
        edges = np.vstack([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
        lengths = np.linalg.norm(vertices[edges[:, 0]] - vertices[edges[:, 1]], axis=1)
        n = len(vertices)
        graph = coo_matrix((lengths, (edges[:, 0], edges[:, 1])), shape=(n, n)).tocsr()
        self.graph = graph.maximum(graph.T)
        self.tip_distance, self.tip_pred = dijkstra(self.graph, indices=tips, return_predecessors=True)
        self.nearest_tip = np.argmin(self.tip_distance, axis=0)
        # The frame: the principal axes; y (longest) from the wrist up to
        # the fingers, z (shortest) the thickness, x from the little finger
        # towards the thumb.
        centre = vertices.mean(axis=0)
        _, axes = np.linalg.eigh((vertices - centre).T @ (vertices - centre))
        z, y = axes[:, 0], axes[:, 2]
        if (vertices[tips[:4]].mean(axis=0) - centre) @ y < 0:
            y = -y
        x = np.cross(y, z)
        if (vertices[tips[4]] - vertices[tips[0]]) @ x < 0:
            x, z = -x, -z
        self.P = (vertices - centre) @ np.column_stack([x, y, z])  # hand coordinates

    def web(self, a, b):
        """Lowest point of the shortest path between fingertips a and b."""
        path, v = [], self.tips[b]
        while v != self.tips[a]:
            path.append(v)
            v = self.tip_pred[a, v]
        pts = self.P[path, :2]
        A, B = self.P[self.tips[a], :2], self.P[self.tips[b], :2]
        u = (B - A) / np.linalg.norm(B - A)
        normal = np.array([-u[1], u[0]])
        return self.P[path[int(np.argmax(np.abs((pts - A) @ normal)))], :2]

    def finger_section(self, centre, axis, thickness, members, slab=0.012):
        """The four vertices of a finger's cross-section at `centre` (across
        `axis`) furthest out along the diagonals of its width and its
        `thickness` direction: front-left, front-right, back-right, back-left."""
        axis = axis / np.linalg.norm(axis)
        thickness = thickness - (thickness @ axis) * axis
        thickness /= np.linalg.norm(thickness)
        width_dir = np.cross(axis, thickness)
        ids = np.where(members & (np.abs((self.P - centre) @ axis) < slab))[0]
        if len(ids) < 8:
            raise SystemExit(f"finger cross-section at {centre} has only {len(ids)} vertices")
        d = self.P[ids] - centre
        width, thick = d @ width_dir, d @ thickness
        width, thick = width / np.ptp(width), thick / np.ptp(thick)
        return [int(ids[np.argmax(sw * width + st * thick)]) for sw, st in ((-1, 1), (1, 1), (1, -1), (-1, -1))]

    def front_back(self, point, radius=0.03):
        """The most frontal and the most dorsal vertex within `radius` of `point` (2D)."""
        near = np.where(np.linalg.norm(self.P[:, :2] - point, axis=1) < radius)[0]
        return int(near[np.argmax(self.P[near, 2])]), int(near[np.argmin(self.P[near, 2])])

    def side_corners(self, y, side, slab=0.01):
        """Front and back corner of the cross-section at height y, on the
        little finger's side (side -1) or the thumb's (+1)."""
        ids = np.where(np.abs(self.P[:, 1] - y) < slab)[0]
        x = self.P[ids, 0] / np.ptp(self.P[ids, 0])
        h = self.P[ids, 2] / np.ptp(self.P[ids, 2])
        return int(ids[np.argmax(side * x + h)]), int(ids[np.argmax(side * x - h)])

    def section_extreme(self, point, front, count=12):
        """The most frontal (or dorsal) of the `count` vertices nearest `point` in 2D."""
        ids = np.argsort(np.linalg.norm(self.P[:, :2] - point, axis=1))[:count]
        z = self.P[ids, 2]
        return int(ids[np.argmax(z) if front else np.argmin(z)])


FINGERS = ("little finger", "ring finger", "middle finger", "index finger", "thumb")


def build(hand):
    P = hand.P
    webs = [hand.web(i, i + 1) for i in range(4)]  # little-ring, ring-middle, middle-index, index-thumb
    width = np.linalg.norm(webs[2] - webs[1])  # a finger's width at its base
    faces = []

    # Palm columns 0..4 (little finger side to index side), rows 0..3 (finger bases to wrist).
    front = [[None] * 5 for _ in range(4)]
    back = [[None] * 5 for _ in range(4)]
    for j in (1, 2, 3):
        front[0][j], back[0][j] = hand.front_back(webs[j - 1] - np.array([0, 0.01]))
    # Outer bases of the little and the index finger: the outer corners of
    # the finger's cross-section through its inner web.
    for j, finger, web_front, outer in ((0, 0, front[0][1], (0, 3)), (4, 3, front[0][3], (1, 2))):
        axis = P[hand.tips[finger]] - P[web_front]
        corners = hand.finger_section(P[web_front], axis, np.array([0, 0, 1.0]), hand.nearest_tip == finger)
        front[0][j], back[0][j] = corners[outer[0]], corners[outer[1]]
    # Rows 1-3 on the index side: the thumb's web, halfway down to the wrist
    # (the thumb's base lies between the two), the wrist's rim; on the little
    # finger's side evenly from its base to the rim.
    wrist_y = P[:, 1].min() + 0.03 * np.ptp(P[:, 1])
    index_side = (webs[3][1], (webs[3][1] + wrist_y) / 2, wrist_y)
    little_top = P[front[0][0], 1]
    for k in (1, 2, 3):
        if k == 1:
            front[k][4], back[k][4] = hand.front_back(webs[3])
        else:
            front[k][4], back[k][4] = hand.side_corners(index_side[k - 1], +1)
        front[k][0], back[k][0] = hand.side_corners(little_top + (wrist_y - little_top) * k / 3, -1)
    # Interior columns: evenly across each row, on the front and on the back.
    for k in (1, 2, 3):
        for grid, is_front in ((front, True), (back, False)):
            a, b = P[grid[k][0], :2], P[grid[k][4], :2]
            for j in (1, 2, 3):
                grid[k][j] = hand.section_extreme(a + (b - a) * j / 4, is_front)

    names = {}

    def name(v, label):
        if v in names:
            raise SystemExit(f"target vertex {v} picked twice: {names[v]}; {label}")
        names[v] = label

    for k in range(4):
        for j in range(5):
            name(front[k][j], f"palm front, row {k}, column {j}")
            name(back[k][j], f"palm back, row {k}, column {j}")
    for k in range(3):
        for j in range(4):
            faces.append([front[k][j], front[k + 1][j], front[k + 1][j + 1], front[k][j + 1]])
            faces.append([back[k][j], back[k][j + 1], back[k + 1][j + 1], back[k + 1][j]])
        faces.append([front[k][0], back[k][0], back[k + 1][0], front[k + 1][0]])
        if k != 1:  # the thumb sits in the middle one
            faces.append([front[k][4], front[k + 1][4], back[k + 1][4], back[k][4]])
    for j in range(4):
        faces.append([front[3][j], back[3][j], back[3][j + 1], front[3][j + 1]])

    # Fingers and thumb: two rings of four quads above the base ring, and a
    # quad over the tip. A finger's cross-sections are taken across its own
    # principal axes (the thumb is turned against the fingers).
    bases = [[front[0][i], front[0][i + 1], back[0][i + 1], back[0][i]] for i in range(4)]
    bases.append([front[1][4], front[2][4], back[2][4], back[1][4]])
    for finger, base in enumerate(bases):
        start, tip = P[base].mean(axis=0), P[hand.tips[finger]]
        # The finger: nearer its tip (along the surface) than its base ring is.
        members = hand.tip_distance[finger] < hand.tip_distance[finger][base].min()
        thickness = np.array([0, 0, 1.0])
        if finger == 4:  # the thumb's own thinnest direction
            d = P[members] - P[members].mean(axis=0)
            thickness = np.linalg.eigh(d.T @ d)[1][:, 0]
        rings = [base]
        for t in (0.4, 0.8):
            corners = hand.finger_section(start + t * (tip - start), tip - start, thickness, members)
            rings.append(align(P, rings[-1], corners))
            for q, v in enumerate(rings[-1]):
                name(v, f"{FINGERS[finger]}, ring {len(rings) - 1}, corner {q}")
        for lower, upper in zip(rings, rings[1:]):
            for q in range(4):
                faces.append([lower[q], lower[(q + 1) % 4], upper[(q + 1) % 4], upper[q]])
        faces.append(list(rings[-1]))
    return faces, names


def align(P, lower, corners):
    """`corners` rotated so that each follows the lower ring's vertex it is nearest to, in order."""
    best = min(range(4), key=lambda r: sum(np.linalg.norm(P[lower[q]] - P[corners[(q + r) % 4]]) for q in range(4)))
    return [corners[(q + best) % 4] for q in range(4)]


def orient(vertices, faces):
    """Faces made consistent with their neighbours, then turned to face outwards."""
    owner = {}
    for f, face in enumerate(faces):
        for a, b in zip(face, face[1:] + face[:1]):
            owner.setdefault(frozenset((a, b)), []).append(f)
    for key, fs in owner.items():
        if len(fs) != 2:
            raise SystemExit(f"layout edge {sorted(key)} has {len(fs)} faces")
    done, stack = {0}, [0]
    while stack:
        f = stack.pop()
        face = faces[f]
        for a, b in zip(face, face[1:] + face[:1]):
            (g,) = [g for g in owner[frozenset((a, b))] if g != f]
            if g in done:
                continue
            other = faces[g]
            if any((x, y) == (a, b) for x, y in zip(other, other[1:] + other[:1])):
                faces[g] = other[::-1]
            done.add(g)
            stack.append(g)
    volume = 0.0
    for face in faces:
        for q in range(1, len(face) - 1):
            volume += np.dot(vertices[face[0]], np.cross(vertices[face[q]], vertices[face[q + 1]]))
    if volume < 0:
        faces[:] = [face[::-1] for face in faces]


def main():
    if len(sys.argv) not in (4, 5):
        raise SystemExit(__doc__)
    vertices, triangles = read_obj(sys.argv[1])
    tips = read_ids(sys.argv[2])
    if len(tips) != 5:
        raise SystemExit(f"{sys.argv[2]}: expected 5 fingertips, found {len(tips)}")
    faces, names = build(Hand(vertices, triangles, tips))
    # Numbered in the order of construction, so that the layouts of two
    # hands made by this script are the same polygon mesh and their
    # landmark files correspond vertex by vertex.
    ids = list(names)
    index = {v: i for i, v in enumerate(ids)}
    faces = [[index[v] for v in face] for face in faces]
    positions = vertices[ids]
    orient(positions, faces)
    euler = len(ids) - len(faces) * 2 + len(faces)
    if euler != 2:
        raise SystemExit(f"layout has Euler characteristic {euler}, expected 2")
    with open(sys.argv[3], "w") as f:
        f.write(f"# quad layout of a hand ({len(faces)} quads), made by make_hand_layout.py\n")
        for v, p in zip(ids, positions):
            f.write(f"v {p[0]:.9g} {p[1]:.9g} {p[2]:.9g}  # target vertex {v}: {names[v]}\n")
        for face in faces:
            f.write("f " + " ".join(str(v + 1) for v in face) + "\n")
    if len(sys.argv) == 5:
        with open(sys.argv[4], "w") as f:
            f.writelines(f"{v}\n" for v in ids)
    print(f"{len(ids)} vertices, {len(faces)} quads")


if __name__ == "__main__":
    main()
