// layout_embedding._core: the C++ half of the Python module. It runs the
// pipelines of `embed`, `quadmesh` and `crossparam` by the same library
// calls as the apps, on meshes handed over as arrays or read here from a
// path (as the apps read it); argument checking and
// the Python-facing classes live in layout_embedding/__init__.py.
#include "io/obj_writer.hpp"

#include "embed/errors.hpp"
#include "embed/landmarks.hpp"
#include "embed/layout_decimation.hpp"
#include "embed/patches.hpp"
#include "embed/path_network.hpp"
#include "embed/problem.hpp"
#include "embed/run.hpp"
#include "map/surface_map.hpp"
#include "quad/quad_mesh.hpp"
#include "quad/smoothing.hpp"

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace nb = nanobind;

namespace {

using Points = nb::ndarray<const double, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
using Indices = nb::ndarray<const std::int32_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

/// A numpy array that owns `values` (moved to the heap, freed with the array).
template <class T>
nb::object to_numpy(std::vector<T> values, std::initializer_list<size_t> shape) {
  auto* owned = new std::vector<T>(std::move(values));
  nb::capsule owner(owned, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::cast(nb::ndarray<nb::numpy, T>(owned->data(), shape, owner));
}

nb::object points_array(const std::vector<Eigen::Vector3d>& points) {
  std::vector<double> flat;
  flat.reserve(points.size() * 3);
  for (const auto& p : points) flat.insert(flat.end(), {p.x(), p.y(), p.z()});
  return to_numpy(std::move(flat), {points.size(), 3});
}

template <size_t K>
nb::object index_array(const std::vector<std::array<int, K>>& rows) {
  std::vector<std::int32_t> flat;
  flat.reserve(rows.size() * K);
  for (const auto& r : rows) flat.insert(flat.end(), r.begin(), r.end());
  return to_numpy(std::move(flat), {rows.size(), K});
}

nb::object int_array(const std::vector<int>& v) {
  return to_numpy(std::vector<std::int32_t>(v.begin(), v.end()), {v.size()});
}

/// A mesh as __init__.py hands it over: (points, face offsets, face corners, name);
/// face f is corners[offsets[f]:offsets[f + 1]].
embed::PolygonSoup to_soup(const Points& points, const Indices& offsets, const Indices& corners,
                           const std::string& source) {
  embed::PolygonSoup soup;
  soup.source = source;
  soup.points.resize(points.shape(0));
  for (size_t i = 0; i < points.shape(0); ++i) soup.points[i] = {points(i, 0), points(i, 1), points(i, 2)};
  const size_t num_faces = offsets.shape(0) == 0 ? 0 : offsets.shape(0) - 1;
  soup.faces.resize(num_faces);
  for (size_t f = 0; f < num_faces; ++f) soup.faces[f].assign(corners.data() + offsets(f), corners.data() + offsets(f + 1));
  return soup;
}

nb::tuple from_soup(const embed::PolygonSoup& soup) {
  std::vector<std::int32_t> offsets{0}, corners;
  for (const auto& f : soup.faces) {
    corners.insert(corners.end(), f.begin(), f.end());
    offsets.push_back(static_cast<std::int32_t>(corners.size()));
  }
  const size_t n = offsets.size(), m = corners.size();
  return nb::make_tuple(points_array(soup.points), to_numpy(std::move(offsets), {n}), to_numpy(std::move(corners), {m}));
}

/// A mesh argument: arrays, or a file the core reads as the apps do (so that
/// what only a file holds, such as its normals, counts as it does there).
struct Mesh {
  Mesh(Points p, Indices o, Indices c, std::string s)
      : points(std::move(p)), offsets(std::move(o)), corners(std::move(c)), source(std::move(s)) {}
  explicit Mesh(const std::string& path) : source(path), file(embed::read_polygon_soup(path)) {}
  Points points;
  Indices offsets, corners;
  std::string source;
  std::optional<embed::PolygonSoup> file;
  embed::PolygonSoup soup() const { return file ? *file : to_soup(points, offsets, corners, source); }
};

/// The settings of every embedding call (what EmbeddingCli parses for the apps).
struct Settings {
  std::string landmarks_path;
  std::vector<int> landmarks;
  std::string algorithm = "bnb";
  std::optional<double> time_limit_s;
  double gap = 0.01;
  int threads = 0;
  std::string orientation = "auto";
  bool fit_layout = false;
  std::string snap = "auto";  ///< embed::layout_snap_named
  bool drop_valence_two = false;  ///< quadmesh's default
  nb::object progress = nb::none();  ///< None or a callable taking a dict
  double progress_interval_s = 0.5;
  bool greedy_init = true;  ///< embed's --no-greedy-init when false

  embed::ProblemOptions problem_options() const {
    embed::ProblemOptions o;
    o.landmarks_path = landmarks_path;
    o.landmarks = landmarks;
    o.orientation = orientation == "flip"   ? embed::OrientationPolicy::Flip
                    : orientation == "keep" ? embed::OrientationPolicy::Keep
                                            : embed::OrientationPolicy::Auto;
    o.fit_layout_to_target = fit_layout;
    o.snap = embed::layout_snap_named(snap);
    o.drop_valence_two = drop_valence_two;
    return o;
  }
};

/// Runs the search with the GIL released. Ctrl-C and a progress callback
/// that raises set branch-and-bound's stop flag and are recorded, not
/// re-raised: the caller gets the best embedding found so far.
class Search {
public:
  explicit Search(const Settings& s) : progress_(s.progress), progress_interval_s_(s.progress_interval_s) {
    settings_.algorithm = *embed::parse_algorithm(s.algorithm);
    auto& bnb = settings_.branch_and_bound;
    bnb.gap = s.gap;
    bnb.threads = s.threads;
    if (s.time_limit_s) bnb.time_limit_s = *s.time_limit_s;
    bnb.greedy_init = s.greedy_init;
    // Python's signal handlers run only on the main thread with the GIL,
    // that is in this callback: branch-and-bound calls it after the batch
    // that ends 50 ms or more after the last call, and it passes one call
    // every progress_interval_s on to the Python callback.
    bnb.progress_interval_s = std::min(s.progress_interval_s, kSignalPoll_s);
    bnb.progress = [this](const embed::BranchAndBoundProgress& p) { on_progress(p); };
    bnb.stop = &stop_;
  }

  embed::EmbedResult run(embed::Embedding& embedding) {
    nb::gil_scoped_release release;
    return embed::run_embedding(embedding, settings_);
  }
  const embed::EmbedSettings& settings() const { return settings_; }
  /// What stopped the search ("KeyboardInterrupt", "progress callback raised ..."), if anything.
  const std::optional<std::string>& interrupted() const { return interrupted_; }

private:
  static constexpr double kSignalPoll_s = 0.05;

  void stop_with(nb::python_error& e) {
    interrupted_ = e.matches(PyExc_KeyboardInterrupt) ? std::string("KeyboardInterrupt")
                                                      : "progress callback raised " + std::string(e.what());
    stop_.store(true);
  }
  void on_progress(const embed::BranchAndBoundProgress& p) {
    if (interrupted_) return;
    nb::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      nb::python_error e;
      stop_with(e);
      return;
    }
    if (progress_.is_none() || p.elapsed_s - last_report_s_ < progress_interval_s_) return;
    last_report_s_ = p.elapsed_s;
    nb::dict d;
    d["elapsed_s"] = p.elapsed_s;
    d["upper_bound"] = p.upper_bound;
    d["lower_bound"] = p.lower_bound;
    d["gap"] = p.gap;
    d["nodes"] = p.nodes;
    d["queue_size"] = p.queue_size;
    try {
      progress_(d);
    } catch (nb::python_error& e) {
      stop_with(e);
    }
  }

  nb::object progress_;
  double progress_interval_s_;
  double last_report_s_ = 0;
  embed::EmbedSettings settings_;
  std::atomic<bool> stop_{false};
  std::optional<std::string> interrupted_;
};

nb::object finite_or_none(double x) { return std::isfinite(x) ? nb::cast(x) : nb::none(); }

/// The embedding's figures as embed's report.json has them.
nb::dict embedding_summary(const embed::Problem& problem, const embed::Embedding& embedding,
                           const embed::EmbedResult& r, const Search& search) {
  nb::dict d;
  d["algorithm"] = embed::to_string(search.settings().algorithm);
  d["complete"] = r.complete;
  d["cost"] = r.complete ? r.cost : embedding.cost();
  d["reason"] = embed::incomplete_reason(r);
  d["interrupted"] = search.interrupted() ? nb::cast(*search.interrupted()) : nb::none();
  d["seconds"] = r.seconds;
  d["layout_flipped"] = problem.layout_flipped;
  d["warnings"] = problem.warnings;
  d["landmarks"] = int_array(problem.landmarks);
  d["insertion_sequence"] = int_array(embedding.insertion_sequence());
  if (r.branch_and_bound) {
    const auto& b = *r.branch_and_bound;
    d["lower_bound"] = finite_or_none(b.lower_bound);
    d["gap"] = b.gap;
    d["proven"] = b.proven;
    d["nodes"] = b.nodes;
    d["time_to_best_s"] = b.time_to_best_s;
    d["best_from"] = b.best_from;
    std::vector<double> events;
    for (const auto& e : b.events) events.insert(events.end(), {e.time_s, e.upper_bound, e.lower_bound});
    d["bound_events"] = to_numpy(std::move(events), {b.events.size(), 3});
  } else {
    d["lower_bound"] = nb::none();
    d["gap"] = nb::none();
    d["proven"] = false;
    d["bound_events"] = to_numpy(std::vector<double>{}, {0, 3});
  }
  return d;
}

nb::dict network_arrays(const embed::PathNetwork& network) {
  const auto& mesh = network.mesh;
  std::vector<Eigen::Vector3d> points(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) points[v] = mesh.position(v);
  std::vector<std::array<int, 3>> faces(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) faces[f] = mesh.face_vertices(f);
  const auto& layout = network.layout_mesh();
  std::vector<std::array<int, 2>> edges;
  nb::list paths;
  for (auto l_e : layout.edges()) {
    const auto h = layout.halfedge_handle(l_e, 0);
    edges.push_back({layout.from_vertex_handle(h).idx(), layout.to_vertex_handle(h).idx()});
    const auto& path = network.paths[l_e.idx()];
    std::vector<Eigen::Vector3d> at(path.size());
    for (size_t k = 0; k < path.size(); ++k) at[k] = mesh.position(path[k]);
    paths.append(nb::make_tuple(int_array(path), points_array(at)));
  }
  nb::dict d;
  d["vertices"] = points_array(points);
  d["faces"] = index_array(faces);
  d["face_patch"] = network.face_patch.size() == faces.size() ? int_array(network.face_patch)
                                                              : int_array(std::vector<int>(faces.size(), -1));
  d["layout_edges"] = index_array(edges);
  d["paths"] = paths;
  return d;
}

nb::dict smoothing_summary(const quad::SmoothingResult& s) {
  nb::dict d;
  d["length_before"] = s.length_before;
  d["length_after"] = s.length_after;
  d["seconds"] = s.seconds;
  return d;
}

/// One model embedded: problem, embedding, result and network, kept
/// together because the embedding and network point at the problem's layout.
struct Embedded {
  embed::Problem problem;
  std::unique_ptr<embed::Embedding> embedding;
  embed::EmbedResult result;
  embed::PathNetwork network;
  std::optional<quad::SmoothingResult> smoothed;
  nb::dict summary;
};

std::unique_ptr<Embedded> embed_model(const Mesh& layout, const Mesh& target, const Settings& settings) {
  auto e = std::make_unique<Embedded>();
  embed::PolygonSoup target_soup = target.soup(), layout_soup = layout.soup();
  {
    nb::gil_scoped_release release;
    e->problem = embed::make_problem(std::move(target_soup), std::move(layout_soup), settings.problem_options());
  }
  e->embedding = std::make_unique<embed::Embedding>(e->problem.layout, e->problem.target, e->problem.landmarks);
  Search search(settings);
  e->result = search.run(*e->embedding);
  e->summary = embedding_summary(e->problem, *e->embedding, e->result, search);
  return e;
}

/// The patch check every app makes before using a complete embedding.
void require_valid_patches(const embed::Embedding& embedding) {
  const auto problems = embed::check_patches(embedding, embed::compute_patches(embedding));
  if (!problems.empty()) throw std::logic_error(problems.front());
}

nb::dict embed_call(const Mesh& layout, const Mesh& target, const Settings& settings, bool smooth) {
  auto e = embed_model(layout, target, settings);
  nb::dict d = e->summary;
  {
    nb::gil_scoped_release release;
    if (e->embedding->is_complete()) require_valid_patches(*e->embedding);
    e->network = embed::make_path_network(*e->embedding);
    if (smooth && e->result.complete) e->smoothed = quad::smooth_paths(e->network);
  }
  for (auto [k, v] : network_arrays(e->network)) d[k] = v;
  d["smoothing"] = e->smoothed ? nb::object(smoothing_summary(*e->smoothed)) : nb::none();
  return d;
}

/// quadmesh's message for a layout it cannot embed.
[[noreturn]] void refuse_incomplete(const Mesh& layout, const Mesh& target, const Embedded& e) {
  throw embed::InputError("cannot embed layout '" + layout.source + "' into '" + target.source +
                          "': " + embed::incomplete_reason(e.result));
}

nb::dict quadmesh_call(const Mesh& layout, const Mesh& target, const Settings& settings, double edge_length,
                       int faces, double max_aspect, bool smooth, bool relax) {
  auto e = embed_model(layout, target, settings);
  if (!e->result.complete) refuse_incomplete(layout, target, *e);
  quad::QuadMeshOptions options;
  options.edge_length = edge_length;
  options.faces = faces;
  options.max_aspect = max_aspect;
  options.relax = relax;
  quad::QuadMeshResult quads;
  quad::QuadQuality quality;
  {
    nb::gil_scoped_release release;
    require_valid_patches(*e->embedding);
    e->network = embed::make_path_network(*e->embedding);
    if (smooth) e->smoothed = quad::smooth_paths(e->network);
    quads = quad::make_quad_mesh(e->network, options);
    quality = quad::measure_quality(quads.mesh, static_cast<int>(quads.layout.patches.size()), e->network.mesh,
                                    e->network.face_patch);
  }
  nb::dict q;  // the keys and order of quadmesh's report.json
  q["quad_count"] = quality.quad_count;
  q["patch_count"] = quality.patch_count;
  q["min_scaled_jacobian"] = quality.min_scaled_jacobian;
  q["mean_scaled_jacobian"] = quality.mean_scaled_jacobian;
  q["max_angle_deviation_deg"] = quality.max_angle_deviation_deg;
  q["median_aspect_ratio"] = quality.median_aspect_ratio;
  q["p90_aspect_ratio"] = quality.p90_aspect_ratio;
  q["flipped_quads"] = quality.flipped_quads;
  q["degenerate_quads"] = quality.degenerate_quads;
  q["hausdorff_relative"] = quality.hausdorff_relative;
  nb::dict valences;
  for (const auto& [valence, count] : quality.irregular_valences) valences[std::to_string(valence).c_str()] = count;
  q["irregular_vertices"] = valences;
  q["boundary_vertices"] = quality.boundary_vertices;
  q["vertices"] = quads.mesh.points.size();

  std::vector<int> layout_face(quads.mesh.quad_patch.size());
  for (size_t k = 0; k < layout_face.size(); ++k) layout_face[k] = quads.layout.patch_face[quads.mesh.quad_patch[k]];
  nb::dict d;
  d["vertices"] = points_array(quads.mesh.points);
  d["quads"] = index_array(quads.mesh.quads);
  d["patch"] = int_array(quads.mesh.quad_patch);
  d["layout_face"] = int_array(layout_face);
  d["quality"] = q;
  d["edge_length"] = quads.edge_length;
  d["notices"] = quads.notices;
  d["embedding"] = e->summary;
  d["smoothing"] = e->smoothed ? nb::object(smoothing_summary(*e->smoothed)) : nb::none();
  nb::dict relaxation;  // the keys and order of quadmesh's report.json
  relaxation["moves"] = quads.relaxation.moves;
  relaxation["inverted_before"] = quads.relaxation.inverted_before;
  relaxation["inverted_after"] = quads.relaxation.inverted_after;
  relaxation["min_scaled_jacobian_before"] = quads.relaxation.min_scaled_jacobian_before;
  relaxation["min_scaled_jacobian_after"] = quads.relaxation.min_scaled_jacobian_after;
  relaxation["max_landmark_shift"] = quads.relaxation.max_anchor_shift;
  relaxation["untangled"] = quads.relaxation.untangled;
  d["relaxation"] = relaxation;
  return d;
}

/// crossparam's result, kept in C++: the two original meshes and both vertex maps.
class Map {
public:
  Map(embed::RefinableMesh a, embed::RefinableMesh b, map::CrossParameterization m)
      : a_(std::move(a)), b_(std::move(b)), m_(std::move(m)) {}

  /// Images on B of points of A given as faces of A and barycentric
  /// coordinates: the piecewise-linear map through the vertex images (the
  /// map whose distortion is measured).
  nb::object a_to_b(const Indices& faces, const Points& bary) const { return apply(a_, b_, m_.a_to_b, faces, bary); }
  nb::object b_to_a(const Indices& faces, const Points& bary) const { return apply(b_, a_, m_.b_to_a, faces, bary); }
  /// The same for points given by position, each first moved to its closest point on the source.
  nb::object a_to_b_points(const Points& points) { return apply_at(locator(true), a_, b_, m_.a_to_b, points); }
  nb::object b_to_a_points(const Points& points) { return apply_at(locator(false), b_, a_, m_.b_to_a, points); }
  nb::object vertex_images(bool a_side) const {
    const auto& vm = a_side ? m_.a_to_b : m_.b_to_a;
    const auto& target = a_side ? b_ : a_;
    std::vector<Eigen::Vector3d> points;
    for (const auto& p : vm.image) points.push_back(map::position(target, p));
    return points_array(points);
  }
  /// The vertex images as faces of the other mesh and barycentric coordinates.
  nb::tuple vertex_surface_points(bool a_side) const {
    const auto& vm = a_side ? m_.a_to_b : m_.b_to_a;
    std::vector<int> faces;
    std::vector<Eigen::Vector3d> bary;
    for (const auto& p : vm.image) {
      faces.push_back(p.face);
      bary.push_back(p.barycentric);
    }
    return nb::make_tuple(int_array(faces), points_array(bary));
  }
  /// The exact map, the common refinement of both meshes (crossparam's
  /// overlay.obj and overlay_on_b.obj): (points on A, face offsets, face
  /// corners, points on B).
  nb::tuple overlay() const {
    embed::PolygonSoup on_a;
    on_a.points = m_.overlay.on_a;
    on_a.faces = m_.overlay.faces;
    const nb::tuple a = from_soup(on_a);
    return nb::make_tuple(a[0], a[1], a[2], points_array(m_.overlay.on_b));
  }
  void save(const std::string& path) const { map::write_map(path, m_, a_.num_faces(), b_.num_faces()); }
  const map::CrossParameterization& figures() const { return m_; }

private:
  static nb::object apply(const embed::RefinableMesh& from, const embed::RefinableMesh& to, const map::VertexMap& vm,
                          const Indices& faces, const Points& bary) {
    if (faces.shape(0) != bary.shape(0))
      throw embed::InputError("map: " + std::to_string(faces.shape(0)) + " faces but " +
                              std::to_string(bary.shape(0)) + " barycentric coordinates");
    std::vector<Eigen::Vector3d> out(faces.shape(0));
    for (size_t i = 0; i < out.size(); ++i) {
      const int f = faces(i);
      if (f < 0 || f >= from.num_faces())
        throw embed::InputError("map: point " + std::to_string(i) + ": face " + std::to_string(f) +
                                " out of range (mesh has " + std::to_string(from.num_faces()) + " faces)");
      const auto corners = from.face_vertices(f);
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) p += bary(i, k) * map::position(to, vm.image[corners[k]]);
      out[i] = p;
    }
    return points_array(out);
  }

  const map::SurfaceLocator& locator(bool a_side) {
    auto& l = a_side ? locator_a_ : locator_b_;
    if (!l) l = std::make_unique<map::SurfaceLocator>(a_side ? a_ : b_);
    return *l;
  }
  static nb::object apply_at(const map::SurfaceLocator& locator, const embed::RefinableMesh& from,
                             const embed::RefinableMesh& to, const map::VertexMap& vm, const Points& points) {
    std::vector<Eigen::Vector3d> out(points.shape(0));
    for (size_t i = 0; i < out.size(); ++i) {
      const Eigen::Vector3d p(points(i, 0), points(i, 1), points(i, 2));
      if (!p.allFinite())
        throw embed::InputError("map: point " + std::to_string(i) + " has a non-finite coordinate");
      const map::SurfacePoint s = locator.locate(p);
      const auto corners = from.face_vertices(s.face);
      out[i].setZero();
      for (int k = 0; k < 3; ++k) out[i] += s.barycentric[k] * map::position(to, vm.image[corners[k]]);
    }
    return points_array(out);
  }

  embed::RefinableMesh a_, b_;
  map::CrossParameterization m_;
  std::unique_ptr<map::SurfaceLocator> locator_a_, locator_b_;
};

nb::dict distortion_summary(const map::Distortion& d) {
  nb::dict j;  // the keys of crossparam's report.json
  j["flipped_triangles"] = d.flipped_count;
  j["max_area_ratio"] = d.max_area_ratio;
  j["mean_area_ratio"] = d.mean_area_ratio;
  j["max_conformal_ratio"] = d.max_conformal_ratio;
  j["mean_conformal_ratio"] = d.mean_conformal_ratio;
  j["max_symmetric_dirichlet"] = d.max_symmetric_dirichlet;
  j["mean_symmetric_dirichlet"] = d.mean_symmetric_dirichlet;
  j["conformal_ratio"] = to_numpy(std::vector<double>(d.conformal_ratio), {d.conformal_ratio.size()});
  j["area_ratio"] = to_numpy(std::vector<double>(d.area_ratio), {d.area_ratio.size()});
  std::vector<std::int32_t> flipped(d.flipped.begin(), d.flipped.end());
  j["flipped"] = to_numpy(std::move(flipped), {d.flipped.size()});
  return j;
}

nb::tuple crossparam_call(const Mesh& layout, const Mesh& layout_b, const Mesh& a, const Mesh& b,
                          const Settings& settings_a, const Settings& settings_b, bool smooth, bool overlay,
                          bool relax) {
  std::unique_ptr<Embedded> models[2];
  for (int k = 0; k < 2; ++k) {
    const Mesh& target = k == 0 ? a : b;
    const Mesh& model_layout = k == 0 ? layout : layout_b;
    const Settings& settings = k == 0 ? settings_a : settings_b;
    models[k] = embed_model(model_layout, target, settings);
    Embedded& m = *models[k];
    if (!m.result.complete || !embed::has_valid_patches(*m.embedding))
      throw embed::InputError("cannot embed layout '" + model_layout.source + "' into '" + target.source +
                              "' with " + settings.algorithm);
    nb::gil_scoped_release release;
    m.network = embed::make_path_network(*m.embedding);
    if (smooth) m.smoothed = quad::smooth_paths(m.network);
  }
  Embedded &ma = *models[0], &mb = *models[1];
  if (ma.problem.layout_topology.num_boundary_loops > 0)
    throw embed::InputError("layout '" + layout.source + "' has a boundary: a disk layout maps only the region " +
                            "inside it, and crossparam maps whole models (use closed layouts)");
  if (ma.problem.layout_flipped != mb.problem.layout_flipped)
    throw embed::InputError("the layout faces along A's surface but against B's (or the other way round): "
                            "the two models are oriented differently");
  std::optional<map::CrossParameterization> m;
  {
    nb::gil_scoped_release release;
    map::MapSettings map_settings;
    map_settings.overlay = overlay;
    if (!relax) map_settings.relaxation.max_sweeps = 0;
    m = map::cross_parameterize(ma.network, ma.problem.target, mb.network, mb.problem.target, map_settings);
  }
  nb::dict figures;
  figures["flipped_triangles"] = m->distortion_a_to_b.flipped_count + m->distortion_b_to_a.flipped_count;
  figures["a_to_b"] = distortion_summary(m->distortion_a_to_b);
  figures["b_to_a"] = distortion_summary(m->distortion_b_to_a);
  nb::dict optimization;  // the keys of crossparam's report.json
  optimization["energy_start"] = m->energy_start;
  optimization["energy_final"] = m->energy_final;
  optimization["rounds"] = m->rounds;
  optimization["stopped"] = m->optimization_stopped;
  optimization["kept"] = m->optimized ? "optimized" : "tutte";
  figures["optimization"] = optimization;
  nb::dict untangling;
  untangling["flipped_before"] = m->flipped_before_untangling;
  untangling["moves"] = m->untangling_moves;
  untangling["unfolding_moves"] = m->unfolding_moves;
  figures["untangling"] = untangling;
  nb::dict relaxation;
  for (const auto& [name, r] : {std::pair{"a_to_b", &m->relaxation_a_to_b}, std::pair{"b_to_a", &m->relaxation_b_to_a}}) {
    nb::dict d;
    d["sweeps"] = r->sweeps;
    d["newton_steps"] = r->newton_steps;
    d["moves"] = r->moves;
    d["energy_before"] = r->energy_before;
    d["energy_after"] = r->energy_after;
    d["mean_shift"] = r->mean_shift;
    d["max_shift"] = r->max_shift;
    relaxation[name] = d;
  }
  figures["relaxation"] = relaxation;
  if (!m->overlay_problem.empty()) figures["overlay_problem"] = m->overlay_problem;
  figures["map_s"] = m->seconds;
  figures["a"] = ma.summary;
  figures["b"] = mb.summary;
  auto result = std::make_unique<Map>(ma.problem.target, mb.problem.target, std::move(*m));
  return nb::make_tuple(nb::cast(result.release(), nb::rv_policy::take_ownership), figures);
}

nb::tuple make_layout_call(const Mesh& mesh, const std::vector<int>& landmarks) {
  const embed::PolygonSoup soup = mesh.soup();
  embed::LayoutDecimationResult result;
  {
    nb::gil_scoped_release release;
    embed::check_decimation_input(soup);
    const embed::RefinableMesh target(soup);
    embed::check_landmark_ids(landmarks, -1, target.num_vertices(), "landmarks");
    embed::check_landmarks(landmarks, target, "landmarks");
    result = embed::decimate_to_landmarks(soup, landmarks);
  }
  return from_soup(result.layout);
}

void write_obj_call(const std::string& path, const Mesh& mesh) {
  const embed::PolygonSoup soup = mesh.soup();
  io::PolygonSurface surface;
  surface.points = soup.points;
  surface.polygons = soup.faces;
  io::write_obj(path, surface);
}

}  // namespace

NB_MODULE(_core, m) {
  m.doc() = "C++ core of layout_embedding (use the package, not this module)";
  m.attr("__version__") = LE_VERSION;
  nb::exception<embed::InputError>(m, "InputError", PyExc_ValueError);

  nb::class_<Mesh>(m, "Mesh")
      .def(nb::init<Points, Indices, Indices, std::string>())
      .def(nb::init<const std::string&>());
  nb::class_<Settings>(m, "Settings")
      .def(nb::init<>())
      .def_rw("landmarks_path", &Settings::landmarks_path)
      .def_rw("landmarks", &Settings::landmarks)
      .def_rw("algorithm", &Settings::algorithm)
      .def_rw("time_limit_s", &Settings::time_limit_s, nb::for_setter(nb::arg("value").none()))
      .def_rw("gap", &Settings::gap)
      .def_rw("threads", &Settings::threads)
      .def_rw("orientation", &Settings::orientation)
      .def_rw("fit_layout", &Settings::fit_layout)
      .def_rw("snap", &Settings::snap)
      .def_rw("drop_valence_two", &Settings::drop_valence_two)
      .def_rw("progress", &Settings::progress, nb::for_setter(nb::arg("value").none()))
      .def_rw("progress_interval_s", &Settings::progress_interval_s)
      .def_rw("greedy_init", &Settings::greedy_init);
  nb::class_<Map>(m, "Map")
      .def("a_to_b", &Map::a_to_b)
      .def("b_to_a", &Map::b_to_a)
      .def("a_to_b_points", &Map::a_to_b_points)
      .def("b_to_a_points", &Map::b_to_a_points)
      .def("vertex_images", &Map::vertex_images)
      .def("vertex_surface_points", &Map::vertex_surface_points)
      .def("overlay", &Map::overlay)
      .def("save", &Map::save);

  m.def("read_mesh", [](const std::string& path) { return from_soup(embed::read_polygon_soup(path)); });
  m.def("embed", &embed_call);
  m.def("quadmesh", &quadmesh_call);
  m.def("crossparam", &crossparam_call);
  m.def("make_layout", &make_layout_call);
  m.def("write_obj", &write_obj_call);
}
