"""Every documented bad input raises InputError (a ValueError) with the
message the command line prints after "error: "; nothing is returned."""
import re
from pathlib import Path

import numpy as np
import pytest

import layout_embedding as le

from conftest import BROKEN, FISH, SPHERE, cli_error, shared


def test_input_error_is_a_value_error():
    assert issubclass(le.InputError, ValueError)


@pytest.mark.parametrize("folder", ["target_nonmanifold_duplicate_face", "target_genus1_torus_with_cube_layout"])
def test_broken_targets_give_the_cli_message(folder):
    base = shared(BROKEN / folder)
    args = (base / "layout_cube.obj", base / "target.obj")
    expected = cli_error("embed", *args, "--landmarks", base / "landmarks_cube.vts")
    with pytest.raises(le.InputError) as error:
        le.embed(*args, landmarks=base / "landmarks_cube.vts")
    assert str(error.value) == expected
    assert ("non-manifold" in expected) or ("genus 1" in expected)


def test_wrong_landmark_count_gives_the_cli_message():
    layout, target = shared(SPHERE / "layout_cube.obj"), SPHERE / "target.obj"
    wrong = SPHERE / "landmarks_octahedron.vts"  # 6 landmarks for the cube's 8 vertices
    expected = cli_error("embed", layout, target, "--landmarks", wrong)
    assert "has 6 landmarks but the layout has 8 vertices" in expected
    with pytest.raises(le.InputError) as error:
        le.embed(layout, target, landmarks=wrong)
    assert str(error.value) == expected
    # The same refusal for ids given as an array, naming them instead of a file.
    with pytest.raises(le.InputError, match=r"^landmarks: has 6 landmarks but the layout has 8 vertices$"):
        le.embed(layout, target, landmarks=np.arange(6))


def test_nan_coordinate_gives_the_cli_message(tmp_path):
    lines = (FISH / "fish.obj").read_text().splitlines()
    vertex_lines = [i for i, l in enumerate(lines) if l.startswith("v ")]
    lines[vertex_lines[3]] = "v nan 0 0"
    target = tmp_path / "nan.obj"
    target.write_text("\n".join(lines) + "\n")
    layout = FISH / "fish_layout.obj"
    expected = cli_error("embed", layout, target)
    assert "vertex 3" in expected and "non-finite" in expected and str(target) in expected
    with pytest.raises(le.InputError) as error:
        le.embed(layout, target)
    assert str(error.value) == expected
    # From arrays the library's surface check names the array and the vertex.
    v, f = le.read_mesh(FISH / "fish.obj")
    v[3, 1] = np.nan
    with pytest.raises(le.InputError, match=r"^<target array>: target: vertex 3 has a non-finite coordinate$"):
        le.embed(layout, (v, f))


def test_array_problems_name_the_array_and_element():
    v, f = le.read_mesh(FISH / "fish.obj")
    layout = FISH / "fish_layout.obj"
    bad = f.copy()
    bad[7, 2] = len(v) + 5
    with pytest.raises(le.InputError, match=r"^<target array>: .*face 7"):
        le.embed(layout, (v, bad))
    with pytest.raises(le.InputError, match=r"^<target array>: vertices must be an \(n, 3\) array"):
        le.embed(layout, (v[:, :2], f))
    with pytest.raises(le.InputError, match=r"^<target array>: faces must hold integer"):
        le.embed(layout, (v, f.astype(float)))
    with pytest.raises(le.InputError, match=r"^<target array>: expected a \(vertices, faces\) tuple"):
        le.embed(layout, 42)
    # Indices beyond 32 bits must not wrap around into valid ones.
    huge = f.astype(np.int64)
    huge[0, 0] = 2**32
    with pytest.raises(le.InputError, match=r"face 0"):
        le.embed(layout, (v, huge))


def test_missing_file_names_it():
    with pytest.raises(le.InputError, match=re.escape("/no/such/target.obj")):
        le.embed(FISH / "fish_layout.obj", "/no/such/target.obj")


def test_quadmesh_refuses_a_bad_edge_length_as_the_cli_does():
    expected = cli_error("quadmesh", "--layout", FISH / "fish_layout.obj", FISH / "fish.obj", "--edge-length", "-1")
    assert expected == "--edge-length must be a positive length, got -1"
    with pytest.raises(le.InputError, match=r"^edge_length must be a positive length, got -1"):
        le.quadmesh(FISH / "fish_layout.obj", FISH / "fish.obj", edge_length=-1)


def test_bad_settings_raise_value_errors():
    for kwargs in ({"algo": "nope"}, {"gap": 2}, {"time_limit": 0}, {"threads": -1}, {"progress": 3},
                   {"snap": "corners"}):
        with pytest.raises(ValueError):
            le.embed(FISH / "fish_layout.obj", FISH / "fish.obj", **kwargs)


def test_quadmesh_refuses_a_max_aspect_below_one():
    for bad in (0.5, float("nan")):
        with pytest.raises(le.InputError, match=r"^max_aspect must be at least 1"):
            le.quadmesh(FISH / "fish_layout.obj", FISH / "fish.obj", max_aspect=bad)
