#pragma once
// Landmarks: which target vertex each layout vertex sits on.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace embed {

class RefinableMesh;

/// Reads a landmark file: line i gives the 0-based target vertex of layout
/// vertex i, as `id`, `id x y z` (SHREC/BIM .vts) or `lk id` (.pinned).
/// Blank lines and lines starting with '#' are skipped.
/// @param num_layout_vertices  the count required; negative accepts any count.
/// @throw InputError naming file and line for malformed lines, a count
///        different from `num_layout_vertices`, or an index out of range.
std::vector<int> read_landmark_file(const std::string& path, int num_layout_vertices,
                                    int num_target_vertices);

/// Refuses landmarks given as ids (not read from a file) whose count is not
/// `num_layout_vertices` or that name no target vertex, with the messages
/// of read_landmark_file. @throw InputError starting with `source`.
void check_landmark_ids(const std::vector<int>& ids, int num_layout_vertices, int num_target_vertices,
                        const std::string& source);

/// Refuses a target vertex used by two landmarks and landmarks on the
/// target boundary. @throw InputError starting with `source` (the file).
void check_landmarks(const std::vector<int>& landmarks, const RefinableMesh& target, const std::string& source);

/// Landmarks from a file of vertex ids (read_landmark_file, any count) or,
/// for a mesh file (.obj .off .ply .stl), from its vertex positions snapped
/// to the nearest distinct interior target vertices; then check_landmarks.
/// @throw InputError naming the file
std::vector<int> read_landmarks(const std::string& path, const RefinableMesh& target);

struct SnappedLandmarks {
  std::vector<int> target_vertices;
  std::vector<double> distances;  ///< from each layout vertex to its landmark
};

/// Each layout vertex takes the nearest interior target vertex not already
/// taken by an earlier layout vertex (CGAL kd-tree, incremental search).
SnappedLandmarks snap_landmarks(const std::vector<Eigen::Vector3d>& layout_points,
                                const RefinableMesh& target);

/// Moves and uniformly scales `points` onto the target: first their bounding
/// box onto the target's, then iterative least-squares fits of scale and
/// translation to the nearest target vertices. For layouts modelled in
/// another frame (e.g. a scaled copy of the target).
std::vector<Eigen::Vector3d> fit_to_target(std::vector<Eigen::Vector3d> points, const RefinableMesh& target);

}  // namespace embed
