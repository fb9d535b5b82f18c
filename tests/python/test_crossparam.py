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
        assert pair.optimization[key] == (value if isinstance(value, (str, bool)) else pytest.approx(value, rel=1e-9)), key
    assert pair.report["untangling"] == report["untangling"]
    for side in ("a_to_b", "b_to_a"):
        for key, value in report["relaxation"][side].items():
            assert pair.report["relaxation"][side][key] == pytest.approx(value, rel=1e-9), (side, key)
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


@pytest.fixture(scope="module")
def unrelaxed():
    shared(A), shared(B)
    return le.crossparam(A / "layout_cube.obj", A / "target.obj", B / "target.obj", landmarks_a=A / "landmarks_cube.vts",
                         landmarks_b=B / "landmarks_cube.vts", threads=1, relax=False)


def test_overlay_covers_both_surfaces_and_agrees_with_the_unrelaxed_vertex_map(unrelaxed):
    va, fa = le.read_mesh(A / "target.obj")
    vb, fb = le.read_mesh(B / "target.obj")
    faces, on_a, on_b = unrelaxed.overlay
    assert len(on_a) == len(on_b) > len(va) and len(faces) > len(fa)
    # Its pieces tile each surface: their areas add up to the surface's.
    assert polygon_areas(on_a, faces) == pytest.approx(mesh_area(va, fa), rel=1e-9)
    assert polygon_areas(on_b, faces) == pytest.approx(mesh_area(vb, fb), rel=1e-9)
    # Every vertex of A is an overlay vertex (to rounding), and there its
    # point on B is the vertex map's image.
    images = unrelaxed.a_vertices_on_b
    for v in range(len(va)):
        distance = np.linalg.norm(on_a - va[v], axis=1)
        i = int(np.argmin(distance))
        assert distance[i] < 1e-12, v
        assert np.linalg.norm(on_b[i] - images[v]) < 1e-9, v


def triangle_frames(points):
    """Per triangle, its edge vectors in its own orthonormal frame, and its area."""
    e1, e2 = points[:, 1] - points[:, 0], points[:, 2] - points[:, 0]
    x = e1 / np.linalg.norm(e1, axis=1)[:, None]
    n = np.cross(e1, e2)
    y = np.cross(n, e1)
    y /= np.linalg.norm(y, axis=1)[:, None]
    m = np.stack([np.stack([(e1 * x).sum(1), (e2 * x).sum(1)], 1), np.stack([(e1 * y).sum(1), (e2 * y).sum(1)], 1)], 1)
    return m, 0.5 * np.linalg.norm(n, axis=1)


def relaxation_energy(source_vertices, faces, images, area_scale, area_weight=0.3):  # VertexMapRelaxSettings' default
    """The relaxation's energy, computed here from the positions alone: per
    triangle the square of s1/s2 + s2/s1 + w (a + 1/a) of its map onto the
    image triangle (a = s1 s2 / area_scale), weighted by source area."""
    s_frame, s_area = triangle_frames(source_vertices[faces])
    i_frame, _ = triangle_frames(images[faces])
    s = np.linalg.svd(i_frame @ np.linalg.inv(s_frame), compute_uv=False)
    r = s[:, 0] / s[:, 1]
    a = s[:, 0] * s[:, 1] / area_scale
    return (s_area * (r + 1 / r + area_weight * (a + 1 / a)) ** 2).sum() / s_area.sum()


@pytest.mark.parametrize("side", ["a_to_b", "b_to_a"])
def test_the_relaxation_lowers_the_distortion_and_moves_as_reported(pair, unrelaxed, side):
    source, target = (A, B) if side == "a_to_b" else (B, A)
    vs, fs = le.read_mesh(source / "target.obj")
    vt, _ = le.read_mesh(target / "target.obj")
    relaxed_images = pair.a_vertices_on_b if side == "a_to_b" else pair.b_vertices_on_a
    start_images = unrelaxed.a_vertices_on_b if side == "a_to_b" else unrelaxed.b_vertices_on_a
    assert pair.flipped_triangles == 0 and unrelaxed.flipped_triangles == 0
    relaxation = pair.report["relaxation"][side]
    assert unrelaxed.report["relaxation"][side]["sweeps"] == 0
    # The area term's scale is the map's overall area ratio before the relaxation.
    area_scale = triangle_frames(start_images[fs])[1].sum() / triangle_frames(vs[fs])[1].sum()
    before = relaxation_energy(vs, fs, start_images, area_scale)
    after = relaxation_energy(vs, fs, relaxed_images, area_scale)
    assert before == pytest.approx(relaxation["energy_before"], rel=1e-6)
    assert after == pytest.approx(relaxation["energy_after"], rel=1e-6)
    assert after < before
    # The images left the overlay's by the shifts reported.
    shift = np.linalg.norm(relaxed_images - start_images, axis=1)
    diagonal = np.linalg.norm(vt.max(axis=0) - vt.min(axis=0))
    assert shift.max() == pytest.approx(relaxation["max_shift"] * diagonal, rel=1e-6)
    assert shift.mean() == pytest.approx(relaxation["mean_shift"] * diagonal, rel=1e-6)


def test_overlay_is_empty_unless_asked_for():
    shared(A), shared(B)
    m = le.crossparam(A / "layout_cube.obj", A / "target.obj", B / "target.obj", landmarks_a=A / "landmarks_cube.vts",
                      landmarks_b=B / "landmarks_cube.vts", threads=1, overlay=False)
    faces, on_a, on_b = m.overlay
    assert len(faces) == 0 and on_a.shape == (0, 3) and on_b.shape == (0, 3)
