#pragma once
// The target surface as the embedding works on it: a triangle halfedge mesh
// that can be refined by edge splits (Sec. 3.3, Fig. 6) and restore the
// exact previous connectivity by undoing the last split.
//
// Why not OpenMesh here: branch-and-bound moves one working mesh between
// search states by undoing and redoing insertions; that needs splits with an
// exact inverse and element indices that never change. Original vertices keep
// their input indices; new elements are appended.
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <vector>

namespace embed {

struct PolygonSoup;

/// Halfedge h and its twin are h and h^1; edge of h is h/2.
class RefinableMesh {
public:
  static constexpr int kInvalid = -1;

  RefinableMesh() = default;
  /// Builds from a validated triangle soup (manifold, consistently oriented).
  /// @throw std::invalid_argument if its corner normals are not 3 per triangle
  explicit RefinableMesh(const PolygonSoup& soup);

  int num_vertices() const { return static_cast<int>(pos_.size()); }
  int num_halfedges() const { return static_cast<int>(to_.size()); }
  int num_edges() const { return num_halfedges() / 2; }
  int num_faces() const { return static_cast<int>(face_halfedge_.size()); }

  const Eigen::Vector3d& position(int v) const { return pos_[v]; }
  int to_vertex(int h) const { return to_[h]; }
  int from_vertex(int h) const { return to_[h ^ 1]; }
  int next(int h) const { return next_[h]; }
  int prev(int h) const { return prev_[h]; }
  static int twin(int h) { return h ^ 1; }
  static int edge_of(int h) { return h >> 1; }
  static int halfedge_of(int e, int side = 0) { return 2 * e + side; }
  int face(int h) const { return face_[h]; }
  int face_halfedge(int f) const { return face_halfedge_[f]; }
  /// An outgoing halfedge; for boundary vertices the one with no face.
  int out_halfedge(int v) const { return out_[v]; }
  /// Next outgoing halfedge of the same vertex counter-clockwise (seen from
  /// outside with counter-clockwise faces): it lies across face(h).
  int ccw_rotated(int h) const { return twin(prev(h)); }
  int cw_rotated(int h) const { return next(twin(h)); }
  bool is_boundary_halfedge(int h) const { return face_[h] == kInvalid; }
  bool is_boundary_edge(int e) const {
    return face_[2 * e] == kInvalid || face_[2 * e + 1] == kInvalid;
  }
  bool is_boundary_vertex(int v) const { return face_[out_[v]] == kInvalid; }
  /// Halfedge from a to b, or kInvalid.
  int find_halfedge(int a, int b) const;
  std::array<int, 3> face_vertices(int f) const;
  /// Normal of face f scaled by twice its area.
  Eigen::Vector3d face_area_normal(int f) const;
  /// Sum of the area-weighted normals of the faces around v (not normalised).
  Eigen::Vector3d vertex_normal(int v) const;
  double edge_length(int e) const;
  Eigen::Vector3d edge_midpoint(int e) const;

  /// Splits interior edge e into two at from + t (to - from) (from, to of
  /// halfedge 2e; the midpoint by default), and each of its two triangles
  /// into two. Returns the new vertex. Edge e keeps the half at
  /// from_vertex(2e); the two new faces are num_faces() and num_faces() + 1
  /// from before the call; all other element indices stay valid.
  int split_edge(int e, double t = 0.5);
  /// Restores the connectivity from before the most recent split_edge.
  void undo_split();
  int num_splits() const { return static_cast<int>(splits_.size()); }
  /// Vertices before any split keep indices [0, num_original_vertices()).
  int num_original_vertices() const { return num_vertices() - num_splits(); }
  /// Faces before any split keep indices [0, num_original_faces()).
  int num_original_faces() const { return num_faces() - 2 * num_splits(); }
  /// The face before any split that face f lies in (f itself for those faces).
  int original_face(int f) const { return original_face_[f]; }

  /// The normals the soup gives at its faces' corners (PolygonSoup::corner_normals),
  /// made unit (a zero one stays zero), with those faces' corners.
  struct FileNormals {
    std::vector<std::array<int, 3>> corners;              ///< per face before any split, as in the soup
    std::vector<std::array<Eigen::Vector3d, 3>> normals;  ///< in the order of `corners`
  };
  /// nullptr if the soup gives none. Shared by copies of the mesh: they never change.
  const FileNormals* file_normals() const { return file_normals_.get(); }

  /// The endpoints of the edge whose split created vertex v (v is not original).
  std::array<int, 2> split_endpoints(int v) const {
    const SplitRecord& r = splits_[v - num_original_vertices()];
    return {r.a, r.b};
  }

private:
  struct SplitRecord {
    int edge;
    int a, b;                     // endpoints of the edge that was split
    int b_out;                    // out_halfedge(b) before the split
    int f0_halfedge, f1_halfedge; // face_halfedge of both faces before
  };
  std::vector<Eigen::Vector3d> pos_;
  std::vector<int> out_;
  std::vector<int> to_, next_, prev_, face_;
  std::vector<int> face_halfedge_;
  std::vector<int> original_face_;
  std::shared_ptr<const FileNormals> file_normals_;
  std::vector<SplitRecord> splits_;
};

}  // namespace embed
