"""quadmesh from Python gives the quad mesh and the figures of quadmesh's
report.json; the arrays are checked against the figures independently."""
import numpy as np
import pytest
import trimesh

import layout_embedding as le

from conftest import FISH, ROOT, SPHERE, app_report

# The bundled hand (closed, genus 0) and its 78-quad layout; one thread
# makes branch-and-bound's result the same in every run, here and in quadmesh.
HAND = ROOT / "examples" / "hand"
LAYOUT, TARGET = HAND / "hand_layout.obj", HAND / "hand.obj"


@pytest.fixture(scope="module")
def hand_quads():
    v, f = le.read_mesh(TARGET)
    target = trimesh.Trimesh(v, f, process=False)
    return le.quadmesh(LAYOUT, target, threads=1)


def test_matches_the_report_of_the_command_line(tmp_path, hand_quads):
    report = app_report("quadmesh", tmp_path / "cli", "--layout", LAYOUT, TARGET, "--threads", "1")
    q = hand_quads.quality
    for key in ("quad_count", "patch_count", "flipped_quads", "degenerate_quads", "boundary_vertices", "vertices"):
        assert q[key] == report[key], key
    for key in ("min_scaled_jacobian", "mean_scaled_jacobian", "max_angle_deviation_deg", "median_aspect_ratio",
                "p90_aspect_ratio", "hausdorff_relative"):
        assert q[key] == pytest.approx(report[key], rel=1e-9), key
    assert q["irregular_vertices"] == report["irregular_vertices"]
    assert list(q) == list(report)[1:list(report).index("vertices") + 1]  # same keys, same order
    assert hand_quads.embedding["cost"] == pytest.approx(report["embedding"]["cost"], rel=1e-12)
    assert hand_quads.edge_length == pytest.approx(report["quad_layout"]["edge_length"], rel=1e-12)
    assert hand_quads.relaxation == pytest.approx(report["relaxation"], rel=1e-9)
    assert list(hand_quads.relaxation) == list(report["relaxation"])


def test_arrays_agree_with_the_figures(hand_quads):
    m = hand_quads
    assert m.vertices.shape == (m.quality["vertices"], 3) and m.vertices.dtype == np.float64
    assert m.quads.shape == (m.quality["quad_count"], 4) and m.quads.max() < len(m.vertices)
    assert len(np.unique(m.patch)) == m.quality["patch_count"]
    layout_faces = len(le.read_mesh(LAYOUT)[1])
    assert set(np.unique(m.layout_face)) == set(range(layout_faces))
    # Closed surface: every quad edge is shared by exactly two quads, in opposite directions.
    edges = np.stack([m.quads, np.roll(m.quads, -1, axis=1)], axis=2).reshape(-1, 2)
    directed = {tuple(e) for e in edges}
    assert len(directed) == len(edges)
    assert all((b, a) in directed for a, b in directed)
    # Valences: the count of vertices with each irregular valence, recounted here.
    valence = np.bincount(edges[:, 0], minlength=len(m.vertices))
    counted = {str(k): int(n) for k, n in zip(*np.unique(valence[valence != 4], return_counts=True))}
    assert counted == m.quality["irregular_vertices"]


def test_faces_sets_the_resolution(hand_quads):
    # Without smoothing and relaxation, which move vertices but make no quads;
    # the finer mesh is the fixture's (the target's mean edge length).
    coarse = le.quadmesh(LAYOUT, TARGET, threads=1, faces=800, smooth=False, relax=False)
    assert coarse.smoothing is None
    assert len(coarse.quads) < len(hand_quads.quads)
    assert 0.5 * 800 < len(coarse.quads) < 2 * 800


def test_valence_two_vertices_are_dropped_unless_kept():
    # A cube layout with a vertex at every edge's middle, on a sphere: as
    # the command line does, quadmesh drops those 12 (the cube's 8 corners
    # become its valence-3 vertices) unless asked to keep them.
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float) / np.sqrt(3)
    quads = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]]
    points, middle, octagons = list(corners), {}, []
    for q in quads:
        octagon = []
        for a, b in zip(q, q[1:] + q[:1]):
            key = (min(a, b), max(a, b))
            if key not in middle:
                middle[key] = len(points)
                m = corners[a] + corners[b]
                points.append(m / np.linalg.norm(m))
            octagon += [a, middle[key]]
        octagons.append(octagon)
    layout = (np.array(points), octagons)
    target = SPHERE / "target.obj"
    dropped = le.quadmesh(layout, target, algo="kraevoy")
    kept = le.quadmesh(layout, target, algo="kraevoy", keep_valence_2=True)
    assert len(dropped.embedding["landmarks"]) == 8 and len(kept.embedding["landmarks"]) == 20
    assert len(dropped.embedding["insertion_sequence"]) == 12 and len(kept.embedding["insertion_sequence"]) == 24
    for q in (dropped, kept):
        assert q.quality["patch_count"] == 6
        assert q.quality["irregular_vertices"] == {"3": 8}


def test_a_file_path_counts_the_file_normals_as_the_command_line_does(tmp_path):
    # The fish's file gives one normal per face; given by path, the module
    # reads it as quadmesh does and measures against those normals.
    layout, target = FISH / "fish_layout.obj", FISH / "fish.obj"
    report = app_report("quadmesh", tmp_path / "cli", "--layout", layout, target, "--algo", "kraevoy")
    q = le.quadmesh(layout, target, algo="kraevoy").quality
    for key in ("quad_count", "flipped_quads"):
        assert q[key] == report[key], key
    assert q["mean_scaled_jacobian"] == pytest.approx(report["mean_scaled_jacobian"], rel=1e-9)
