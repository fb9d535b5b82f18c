"""layout_embedding: layout embedding by branch-and-bound (Born, Schmidt,
Kobbelt, EG 2021), quad meshes and inter-surface maps, from Python.

Meshes go in as a ``(vertices, faces)`` tuple, any object with ``vertices``
and ``faces`` attributes (trimesh, meshio-like), or a file path; arrays come
out as numpy. See docs/PYTHON.md.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any, Callable, Optional

import numpy as np

from . import _core
from ._core import InputError, __version__

__all__ = [
    "InputError", "Embedding", "QuadMesh", "Map", "embed", "quadmesh", "crossparam",
    "make_layout", "read_mesh", "write_obj", "DEFAULT_TIME_LIMIT_S", "__version__",
]

_ALGORITHMS = ("bnb", "greedy", "praun", "kraevoy", "schreiner")
_ORIENTATIONS = ("auto", "flip", "keep")
_SNAPS = ("auto", "vertices", "limit")


def _faces_csr(faces, num_vertices: int, name: str):
    """Faces as (offsets, corners) int32: an (m, k) array or a list of polygons."""
    try:
        f = np.asarray(faces)
    except ValueError:  # polygons of different sizes
        f = None
    if f is not None and f.ndim == 2 and f.dtype != object:
        rows = [f.reshape(-1)]
        offsets = np.arange(f.shape[0] + 1, dtype=np.int64) * f.shape[1]
    else:
        polygons = [np.asarray(p).reshape(-1) for p in faces]
        rows = polygons or [np.zeros(0, dtype=np.int32)]
        offsets = np.concatenate([[0], np.cumsum([len(p) for p in polygons])]).astype(np.int64)
    corners = np.concatenate(rows)
    if corners.size and not np.issubdtype(corners.dtype, np.integer):
        raise InputError(f"{name}: faces must hold integer vertex indices, got {corners.dtype}")
    # Out-of-range stays out of range (the library names the face), without
    # wrapping around when narrowed to 32 bits.
    corners = np.clip(corners, -1, num_vertices).astype(np.int32)
    return np.ascontiguousarray(offsets, dtype=np.int32), np.ascontiguousarray(corners)


def _mesh(mesh, name: str) -> "_core.Mesh":
    """A mesh argument as the C++ core takes it; `name` appears in messages."""
    if isinstance(mesh, (str, os.PathLike)):
        return _core.Mesh(os.fspath(mesh))
    if hasattr(mesh, "vertices") and hasattr(mesh, "faces"):
        vertices, faces = mesh.vertices, mesh.faces
    else:
        try:
            vertices, faces = mesh
        except (TypeError, ValueError):
            raise InputError(
                f"{name}: expected a (vertices, faces) tuple, an object with vertices and faces, "
                f"or a file path, got {type(mesh).__name__}"
            ) from None
    v = np.asarray(vertices)
    if v.ndim != 2 or v.shape[1] != 3:
        raise InputError(f"{name}: vertices must be an (n, 3) array, got shape {v.shape}")
    if not np.issubdtype(v.dtype, np.number):
        raise InputError(f"{name}: vertices must be numbers, got {v.dtype}")
    v = np.ascontiguousarray(v, dtype=np.float64)
    offsets, corners = _faces_csr(faces, len(v), name)
    return _core.Mesh(v, offsets, corners, name)


# The apps' --time-limit default (kDefaultTimeLimitS in apps/io/embedding_cli.hpp):
# on some inputs the gap never closes (the fish stalls near 5%), so an
# unlimited search would not end; None removes the limit.
DEFAULT_TIME_LIMIT_S = 30.0


def _settings(landmarks, algo, time_limit, gap, threads, progress, orientation, fit_layout,
              progress_interval=0.5, greedy_init=True, snap="auto"):
    if algo not in _ALGORITHMS:
        raise ValueError(f"algo must be one of {', '.join(_ALGORITHMS)}, got {algo!r}")
    if orientation not in _ORIENTATIONS:
        raise ValueError(f"orientation must be one of {', '.join(_ORIENTATIONS)}, got {orientation!r}")
    if snap not in _SNAPS:
        raise ValueError(f"snap must be one of {', '.join(_SNAPS)}, got {snap!r}")
    if not 0 <= gap <= 1:
        raise ValueError(f"gap must be in [0, 1], got {gap}")
    if time_limit is not None and not time_limit > 0:
        raise ValueError(f"time_limit must be positive, got {time_limit}")
    if not 0 <= threads <= 256:
        raise ValueError(f"threads must be in [0, 256] (0 = all cores), got {threads}")
    if progress is not None and not callable(progress):
        raise ValueError("progress must be callable")
    s = _core.Settings()
    if isinstance(landmarks, (str, os.PathLike)):
        s.landmarks_path = os.fspath(landmarks)
    elif landmarks is not None:
        ids = np.asarray(landmarks)
        if ids.ndim != 1 or (ids.size and not np.issubdtype(ids.dtype, np.integer)):
            raise InputError(f"landmarks: expected one integer vertex index per layout vertex, got {ids.dtype} "
                             f"of shape {ids.shape}")
        if ids.size == 0:
            raise InputError("landmarks: contains no landmarks")
        s.landmarks = np.clip(ids, -1, np.iinfo(np.int32).max).astype(np.int32).tolist()
    s.algorithm = algo
    s.time_limit_s = None if time_limit is None else float(time_limit)
    s.gap = float(gap)
    s.threads = int(threads)
    s.progress = progress
    s.progress_interval_s = float(progress_interval)
    s.greedy_init = bool(greedy_init)
    s.orientation = orientation
    s.fit_layout = bool(fit_layout)
    s.snap = snap
    return s


@dataclass
class Path:
    """One embedded layout edge: refined-target vertex ids and their positions."""
    vertex_ids: np.ndarray
    points: np.ndarray


@dataclass
class Embedding:
    """The result of `embed`: bounds, the refined target and the paths.

    ``complete`` is False when no complete embedding was found (``reason``
    says why, as `embed` prints it); ``interrupted`` names what stopped the
    search early (``"KeyboardInterrupt"`` or the progress callback's
    exception), else None.
    """
    algorithm: str
    complete: bool
    cost: float
    lower_bound: Optional[float]
    gap: Optional[float]
    proven: bool
    reason: str
    interrupted: Optional[str]
    seconds: float
    vertices: np.ndarray
    faces: np.ndarray
    face_patch: np.ndarray
    layout_edges: np.ndarray
    paths: list
    landmarks: np.ndarray
    insertion_sequence: np.ndarray
    bound_events: np.ndarray
    layout_flipped: bool
    warnings: list
    details: dict = field(default_factory=dict)


@dataclass
class QuadMesh:
    """The result of `quadmesh`: quads, their patches and the figures of
    quadmesh's report.json (``quality``)."""
    vertices: np.ndarray
    quads: np.ndarray
    patch: np.ndarray
    layout_face: np.ndarray
    quality: dict
    edge_length: float
    notices: list
    embedding: dict
    smoothing: Optional[dict]
    relaxation: dict


_EMBEDDING_FIELDS = set(Embedding.__dataclass_fields__) - {"details", "paths"}


def _embedding(d: dict) -> Embedding:
    kwargs = {k: d[k] for k in _EMBEDDING_FIELDS}
    paths = [Path(ids, pts) for ids, pts in d["paths"]]
    details = {k: v for k, v in d.items() if k not in _EMBEDDING_FIELDS and k != "paths"}
    return Embedding(paths=paths, details=details, **kwargs)


def embed(layout, target, landmarks=None, algo: str = "bnb", time_limit: Optional[float] = DEFAULT_TIME_LIMIT_S,
          gap: float = 0.01, threads: int = 0, progress: Optional[Callable[[dict], Any]] = None,
          orientation: str = "auto", fit_layout: bool = False, smooth: bool = False,
          progress_interval: float = 0.5, greedy_init: bool = True, snap: str = "auto") -> Embedding:
    """Embeds `layout` into `target` as non-crossing shortest paths, as the
    `embed` command does.

    landmarks: None (nearest target vertex per layout vertex, or per limit
    point: snap, as embed's --snap), a landmark file, or one target vertex
    id per layout vertex. progress: called about
    `progress_interval` seconds during branch-and-bound with a dict (elapsed_s, upper_bound,
    lower_bound, gap, nodes, queue_size); if it raises, or on Ctrl-C, the
    search stops and the best embedding so far is returned. greedy_init:
    False starts branch-and-bound without the greedy incumbent (embed's
    --no-greedy-init).
    """
    s = _settings(landmarks, algo, time_limit, gap, threads, progress, orientation, fit_layout,
                  progress_interval, greedy_init, snap)
    return _embedding(_core.embed(_mesh(layout, "<layout array>"), _mesh(target, "<target array>"), s,
                                  bool(smooth)))


def quadmesh(layout, target, landmarks=None, algo: str = "bnb", time_limit: Optional[float] = DEFAULT_TIME_LIMIT_S,
             gap: float = 0.01, threads: int = 0, progress=None, orientation: str = "auto",
             fit_layout: bool = False, edge_length: Optional[float] = None, faces: Optional[int] = None,
             max_aspect: float = 2.0, smooth: bool = True, relax: bool = True, snap: str = "auto",
             keep_valence_2: bool = False) -> QuadMesh:
    """Quad-remeshes `target` along the embedded `layout`, as the `quadmesh`
    command does. edge_length (model units; default the target's mean edge
    length) or faces (approximate quad count) set the resolution;
    max_aspect (at least 1) bounds how much longer than wide quads may be
    made to lower shear (quadmesh's --max-aspect; 1: squares);
    keep_valence_2 keeps the layout's vertices with two edges as landmarks
    (quadmesh's --keep-valence-2)."""
    if edge_length is not None and faces is not None:
        raise ValueError("give edge_length or faces, not both")
    if edge_length is not None and not (np.isfinite(edge_length) and edge_length > 0):
        raise InputError(f"edge_length must be a positive length, got {edge_length}")
    if faces is not None and not faces > 0:
        raise InputError(f"faces must be a positive count, got {faces}")
    if not (np.isfinite(max_aspect) and max_aspect >= 1):
        raise InputError(f"max_aspect must be at least 1, got {max_aspect}")
    s = _settings(landmarks, algo, time_limit, gap, threads, progress, orientation, fit_layout, snap=snap)
    s.drop_valence_two = not keep_valence_2
    d = _core.quadmesh(_mesh(layout, "<layout array>"), _mesh(target, "<target array>"), s, float(edge_length or 0),
                       int(faces or 0), float(max_aspect), bool(smooth), bool(relax))
    return QuadMesh(**d)


class Map:
    """The result of `crossparam`: a bijection between models A and B.

    ``a_to_b(points)`` maps (n, 3) positions near A (each moved to its
    closest point on A first) to positions on B; ``a_to_b(faces,
    barycentric)`` maps points of A given as face ids of A and barycentric
    coordinates ((n,) and (n, 3)). Between vertices the map is the
    piecewise-linear one through the vertex images, whose distortion and
    flips ``report`` (the figures of crossparam's report.json) holds.
    """

    def __init__(self, core, report: dict):
        self._core = core
        self.report = report
        self.flipped_triangles = report["flipped_triangles"]
        self.distortion_a_to_b = report["a_to_b"]
        self.distortion_b_to_a = report["b_to_a"]
        self.optimization = report["optimization"]

    @property
    def overlay(self):
        """The exact map: the common refinement of A's and B's meshes, as
        (faces, on_a, on_b): convex polygons (an (m, k) array, or a list of
        arrays when sizes differ) and per vertex its point on A and on B,
        (n, 3) each. Empty unless crossparam(..., overlay=True), or if its
        clipping failed (report["overlay_problem"] says why)."""
        on_a, offsets, corners, on_b = self._core.overlay()
        return _faces_from_csr(offsets, corners), on_a, on_b

    @staticmethod
    def _apply(on_points, on_faces, points_or_faces, barycentric):
        if barycentric is None:
            p = np.asarray(points_or_faces, dtype=np.float64)
            if p.ndim != 2 or p.shape[1] != 3:
                raise InputError(f"map: points must be an (n, 3) array, got shape {p.shape}")
            return on_points(np.ascontiguousarray(p))
        f = np.asarray(points_or_faces)
        if f.ndim != 1 or (f.size and not np.issubdtype(f.dtype, np.integer)):
            raise InputError(f"map: faces must be a 1-D integer array, got {f.dtype} of shape {f.shape}")
        b = np.asarray(barycentric, dtype=np.float64)
        if b.ndim != 2 or b.shape[1] != 3:
            raise InputError(f"map: barycentric coordinates must be an (n, 3) array, got shape {b.shape}")
        f = np.clip(f, -1, np.iinfo(np.int32).max).astype(np.int32)
        return on_faces(np.ascontiguousarray(f), np.ascontiguousarray(b))

    def a_to_b(self, points_or_faces, barycentric=None) -> np.ndarray:
        return self._apply(self._core.a_to_b_points, self._core.a_to_b, points_or_faces, barycentric)

    def b_to_a(self, points_or_faces, barycentric=None) -> np.ndarray:
        return self._apply(self._core.b_to_a_points, self._core.b_to_a, points_or_faces, barycentric)

    @property
    def a_vertices_on_b(self) -> np.ndarray:
        """Image on B of every vertex of A, (n_a, 3)."""
        return self._core.vertex_images(True)

    @property
    def b_vertices_on_a(self) -> np.ndarray:
        """Image on A of every vertex of B, (n_b, 3)."""
        return self._core.vertex_images(False)

    def surface_points(self, direction: str = "a_to_b"):
        """The images of the source's vertices as (faces, barycentric) on the
        other model ("a_to_b": per vertex of A, a face of B), as map.txt holds them."""
        if direction not in ("a_to_b", "b_to_a"):
            raise ValueError(f"direction must be 'a_to_b' or 'b_to_a', got {direction!r}")
        return self._core.vertex_surface_points(direction == "a_to_b")

    def save(self, path) -> None:
        """Writes map.txt as crossparam does (docs/FILE_FORMATS.md)."""
        self._core.save(os.fspath(path))


def crossparam(layout, a, b, landmarks_a=None, landmarks_b=None, layout_b=None, algo: str = "bnb",
               time_limit: Optional[float] = DEFAULT_TIME_LIMIT_S, threads: int = 0, smooth: bool = True,
               progress=None, overlay: bool = True, relax: bool = True) -> Map:
    """Maps models `a` and `b` onto each other through one layout embedded
    into both, as the `crossparam` command does. layout_b: the same layout
    with vertex positions on B (for snapping landmarks on B). overlay: build
    the exact map (Map.overlay), as crossparam does. relax: relax the vertex
    maps for lower distortion (report's relaxation; False: they stay on the
    overlay but for the untangling's moves, as crossparam --no-relax)."""
    sa = _settings(landmarks_a, algo, time_limit, 0.01, threads, progress, "auto", False)
    sb = _settings(landmarks_b, algo, time_limit, 0.01, threads, progress, "auto", False)
    la = _mesh(layout, "<layout array>")
    lb = la if layout_b is None else _mesh(layout_b, "<layout_b array>")
    core, report = _core.crossparam(la, lb, _mesh(a, "<A array>"), _mesh(b, "<B array>"), sa, sb, bool(smooth),
                                    bool(overlay), bool(relax))
    return Map(core, report)


def make_layout(mesh, landmarks):
    """A layout template (as `make-layout`): `mesh` decimated until only the
    landmark vertices remain; returns (vertices, faces) with vertex i at
    landmark i."""
    ids = np.asarray(landmarks)
    if ids.ndim != 1 or (ids.size and not np.issubdtype(ids.dtype, np.integer)):
        raise InputError(f"landmarks: expected integer vertex indices, got {ids.dtype} of shape {ids.shape}")
    v, offsets, corners = _core.make_layout(_mesh(mesh, "<mesh array>"), ids.astype(np.int64).tolist())
    return v, _faces_from_csr(offsets, corners)


def _faces_from_csr(offsets, corners):
    sizes = np.diff(offsets)
    if len(sizes) and np.all(sizes == sizes[0]):
        return corners.reshape(len(sizes), int(sizes[0]))
    return [corners[offsets[i]:offsets[i + 1]] for i in range(len(sizes))]


def read_mesh(path):
    """Reads OBJ, OFF, PLY or STL as the apps do; returns (vertices, faces):
    faces an (m, k) int32 array, or a list of arrays when polygon sizes differ."""
    v, offsets, corners = _core.read_mesh(os.fspath(path))
    return v, _faces_from_csr(offsets, corners)


def write_obj(path, mesh) -> None:
    """Writes a mesh (any of the accepted forms; quads and polygons too) as
    OBJ with the apps' writer. The VTK and glTF writers are not offered (the
    module does not link VTK)."""
    if isinstance(mesh, QuadMesh):
        mesh = (mesh.vertices, mesh.quads)
    elif isinstance(mesh, Embedding):
        mesh = (mesh.vertices, mesh.faces)
    _core.write_obj(os.fspath(path), _mesh(mesh, "<mesh array>"))
