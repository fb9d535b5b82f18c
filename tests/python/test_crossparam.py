"""crossparam from Python: the map and figures of crossparam's report.json,
and properties of the map checked independently."""
import numpy as np
import pytest

import layout_embedding as le

from conftest import SHARED, app_report, shared

A = SHARED / "synthetic" / "sphere_f1280_canonical_s0"
B = SHARED / "synthetic" / "ellipsoid_f2000_canonical_s0"


@pytest.fixture(scope="module")
def pair():
    shared(A), shared(B)
    m = le.crossparam(A / "layout_cube.obj", A / "target.obj", B / "target.obj", landmarks_a=A / "landmarks_cube.vts",
                      landmarks_b=B / "landmarks_cube.vts", threads=1)
    return m


def test_matches_the_report_of_the_command_line(tmp_path, pair):
    report = app_report("crossparam", tmp_path / "cli", "--layout", A / "layout_cube.obj", A / "target.obj",
                        B / "target.obj", "--landmarks-a", A / "landmarks_cube.vts", "--landmarks-b",
                        B / "landmarks_cube.vts", "--threads", "1")
    assert pair.flipped_triangles == report["flipped_triangles"]
    for side in ("a_to_b", "b_to_a"):
        for key, value in report[side].items():
            assert pair.report[side][key] == pytest.approx(value, rel=1e-9), (side, key)
    for key, value in report["optimization"].items():
        assert pair.optimization[key] == (value if isinstance(value, str) else pytest.approx(value, rel=1e-9)), key
    assert pair.report["untangling"] == report["untangling"]
    assert pair.report["a"]["cost"] == pytest.approx(report["a"]["cost"], rel=1e-12)
    assert pair.report["b"]["cost"] == pytest.approx(report["b"]["cost"], rel=1e-12)


def test_landmarks_map_to_landmarks_and_points_land_on_b(pair):
    va, fa = le.read_mesh(A / "target.obj")
    vb, fb = le.read_mesh(B / "target.obj")
    ids_a = [int(l.split()[0]) for l in (A / "landmarks_cube.vts").read_text().splitlines() if l.strip()]
    ids_b = [int(l.split()[0]) for l in (B / "landmarks_cube.vts").read_text().splitlines() if l.strip()]
    assert np.allclose(pair.a_vertices_on_b[ids_a], vb[ids_b], atol=1e-12)
    assert np.allclose(pair.b_vertices_on_a[ids_b], va[ids_a], atol=1e-12)
    # A point given by position maps as the same point given by face and barycentric coordinates.
    rng = np.random.default_rng(1)
    faces = rng.integers(0, len(fa), 50)
    bary = rng.dirichlet([1, 1, 1], 50)
    points = np.einsum("nk,nkd->nd", bary, va[fa[faces]])
    assert np.allclose(pair.a_to_b(points), pair.a_to_b(faces, bary), atol=1e-9)
    # Vertex positions of A map to the vertex images.
    assert np.allclose(pair.a_to_b(va), pair.a_vertices_on_b, atol=1e-9)
    # Images lie on B: the ellipsoid's implicit equation, fitted from B's vertices.
    scale = np.abs(vb).max(axis=0)
    on_b = ((pair.a_to_b(points) / scale) ** 2).sum(axis=1)
    assert np.all(on_b < 1 + 1e-9)


def test_distortion_arrays_agree_with_the_figures(pair):
    d = pair.distortion_a_to_b
    assert int(d["flipped"].sum()) == d["flipped_triangles"]
    assert d["max_conformal_ratio"] == pytest.approx(d["conformal_ratio"].max(), rel=1e-12)
    assert pair.flipped_triangles == d["flipped_triangles"] + pair.distortion_b_to_a["flipped_triangles"]


def test_save_writes_the_map_file(tmp_path, pair):
    pair.save(tmp_path / "map.txt")
    assert (tmp_path / "map.txt").stat().st_size > 0


def test_bad_map_queries_raise_input_errors(pair):
    with pytest.raises(le.InputError, match="face 99999 out of range"):
        pair.a_to_b(np.array([99999]), np.array([[1.0, 0, 0]]))
    with pytest.raises(le.InputError, match=r"points must be an \(n, 3\) array"):
        pair.a_to_b(np.zeros((3, 2)))


def test_surface_points_give_the_vertex_images(pair):
    vb, fb = le.read_mesh(B / "target.obj")
    faces, bary = pair.surface_points("a_to_b")
    assert np.allclose(bary.sum(axis=1), 1) and (bary >= 0).all()
    assert np.allclose(np.einsum("nk,nkd->nd", bary, vb[fb[faces]]), pair.a_vertices_on_b, atol=1e-12)


def polygon_areas(points, faces):
    """Areas of planar-ish polygons by fan triangulation from their first corner."""
    total = 0.0
    for f in faces:
        p = points[np.asarray(f)]
        total += 0.5 * np.linalg.norm(np.cross(p[1:-1] - p[0], p[2:] - p[0]), axis=1).sum()
    return total


def mesh_area(v, f):
    return 0.5 * np.linalg.norm(np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]), axis=1).sum()


def test_overlay_covers_both_surfaces_and_agrees_with_the_vertex_map(pair):
    va, fa = le.read_mesh(A / "target.obj")
    vb, fb = le.read_mesh(B / "target.obj")
    faces, on_a, on_b = pair.overlay
    assert len(on_a) == len(on_b) > len(va) and len(faces) > len(fa)
    # Its pieces tile each surface: their areas add up to the surface's.
    assert polygon_areas(on_a, faces) == pytest.approx(mesh_area(va, fa), rel=1e-9)
    assert polygon_areas(on_b, faces) == pytest.approx(mesh_area(vb, fb), rel=1e-9)
    # Every vertex of A is an overlay vertex (to rounding), and there its
    # point on B is the vertex map's image.
    images = pair.a_vertices_on_b
    for v in range(len(va)):
        distance = np.linalg.norm(on_a - va[v], axis=1)
        i = int(np.argmin(distance))
        assert distance[i] < 1e-12, v
        assert np.linalg.norm(on_b[i] - images[v]) < 1e-9, v


def test_overlay_is_empty_unless_asked_for():
    shared(A), shared(B)
    m = le.crossparam(A / "layout_cube.obj", A / "target.obj", B / "target.obj", landmarks_a=A / "landmarks_cube.vts",
                      landmarks_b=B / "landmarks_cube.vts", threads=1, overlay=False)
    faces, on_a, on_b = m.overlay
    assert len(faces) == 0 and on_a.shape == (0, 3) and on_b.shape == (0, 3)
