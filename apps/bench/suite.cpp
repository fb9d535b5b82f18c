#include "suite.hpp"

#include "embed/landmarks.hpp"
#include "embed/layout_decimation.hpp"
#include "embed/shapes.hpp"

#include <array>
#include <filesystem>
#include <utility>

namespace bench {

embed::Problem from_files(const std::string& target, const std::string& layout, const std::string& landmarks,
                          bool fit, bool drop_valence_two) {
  embed::ProblemOptions o;
  o.drop_valence_two = drop_valence_two;
  o.target_path = target;
  o.layout_path = layout;
  o.landmarks_path = landmarks;
  o.fit_layout_to_target = fit;
  return embed::load_problem(o);
}

embed::Problem sphere_cube(int frequency, std::uint64_t seed) {
  embed::Problem p;
  p.target_soup = embed::shapes::icosphere(frequency);
  p.target_topology = embed::validate_target(p.target_soup);
  p.target = embed::RefinableMesh(p.target_soup);
  p.layout_soup = embed::shapes::cube_layout();
  p.layout_topology = embed::validate_layout(p.layout_soup);
  p.layout = embed::make_layout_mesh(p.layout_soup);
  p.landmarks = embed::shapes::random_vertices(8, p.target.num_vertices(), seed);
  p.opposed_area_fraction = embed::opposed_area_fraction(p.layout, p.target, p.landmarks);
  if (p.opposed_area_fraction >= embed::ProblemOptions{}.flip_area_fraction) {
    p.layout_soup = embed::reversed(p.layout_soup);
    p.layout = embed::make_layout_mesh(p.layout_soup);
    p.layout_flipped = true;
  }
  return p;
}

std::vector<Case> suite(const std::string& data, bool for_quads) {
  const std::string alexh = data + "/github-7-AlexH-layout-embedding-optimization/data/";
  const std::string oded = data + "/github-odedstein-meshes/objects/";
  const std::string synth = data + "/synthetic/";
  std::vector<Case> cases;
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
    cases.push_back({"sphere20k-cube-s" + std::to_string(seed), [seed] { return sphere_cube(32, seed); }});
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
    cases.push_back({"sphere5k-cube-s" + std::to_string(seed), [seed] { return sphere_cube(16, seed); }});
  auto file_case = [&](const std::string& name, const std::string& t, const std::string& l, const std::string& lm,
                       bool fit) {
    if (!std::filesystem::exists(t)) return;
    cases.push_back({name, [=] { return from_files(t, l, lm, fit, for_quads); }});
  };
  file_case("alexh-cube", alexh + "Cube/cube.obj", alexh + "Cube/cube_layout.obj", "", false);
  file_case("alexh-spot", alexh + "Spot/spot.obj", alexh + "Spot/spot_layout.obj", "", false);
  file_case("alexh-bunny", alexh + "Bunny/bunny.obj", alexh + "Bunny/bunny_layout.obj", "", true);
  for (const char* m : {"fish", "spot"})
    file_case(std::string("oded-") + m + "-low", oded + m + "/" + m + "_low_resolution.obj",
              oded + m + "/" + m + "_control_mesh.obj", "", false);
  file_case("oded-penguin", oded + "penguin/penguin.obj", oded + "penguin/penguin_control_mesh.obj", "", false);
  for (const char* s : {"sphere_f5120_fps_s1", "ellipsoid_f8000_random_s2", "bumpy_f20480_fps_s3",
                        "dumbbell_f20480_fps_s4"})
    for (const char* l : {"cube", "octahedron", "icosahedron"})
      file_case(std::string(s) + "-" + l, synth + s + "/target.obj", synth + s + "/layout_" + l + ".obj",
                synth + s + "/landmarks_" + l + ".vts", false);
  return cases;
}

namespace {

/// Both models' problems with the layout make-layout makes from A and its
/// landmarks (the landmark files are read as crossparam reads them).
std::pair<embed::Problem, embed::Problem> with_decimated_layout(embed::PolygonSoup a, const std::string& landmarks_a,
                                                                embed::PolygonSoup b, const std::string& landmarks_b) {
  embed::check_decimation_input(a);
  const std::vector<int> ids = embed::read_landmarks(landmarks_a, embed::RefinableMesh(a));
  const embed::PolygonSoup layout = embed::decimate_to_landmarks(a, ids).layout;
  embed::ProblemOptions options;
  options.landmarks_path = landmarks_a;
  embed::Problem pa = embed::make_problem(std::move(a), layout, options);
  options.landmarks_path = landmarks_b;
  embed::Problem pb = embed::make_problem(std::move(b), layout, options);
  return {std::move(pa), std::move(pb)};
}

}  // namespace

std::vector<MapPair> map_pairs(const std::string& data) {
  std::vector<MapPair> pairs;
  const std::string synth = data + "/synthetic/";
  const std::vector<std::array<const char*, 3>> synthetic = {
      {"sphere_f5120_fps_s1", "ellipsoid_f8000_random_s2", "cube"},
      {"sphere_f5120_fps_s1", "bumpy_f5120_canonical_s0", "icosahedron"},
      {"bumpy_f20480_fps_s3", "dumbbell_f20480_fps_s4", "octahedron"},
      {"ellipsoid_f2000_canonical_s0", "dumbbell_f5120_canonical_s0", "cube"}};
  for (const auto& [a, b, layout] : synthetic) {
    auto files = [&, layout = std::string(layout)](const std::string& shape) {
      return std::array<std::string, 3>{synth + shape + "/target.obj", synth + shape + "/layout_" + layout + ".obj",
                                        synth + shape + "/landmarks_" + layout + ".vts"};
    };
    const auto fa = files(a), fb = files(b);
    pairs.push_back({std::string(a) + " -> " + b + " (" + layout + ")",
                     {fa[0], fa[1], fa[2], fb[0], fb[1], fb[2]},
                     [=] {
                       return std::pair{from_files(fa[0], fa[1], fa[2], false), from_files(fb[0], fb[1], fb[2], false)};
                     }});
  }
  const std::string yang = data + "/github-patr-schm-surface-maps/data/meshes/yang2020/";
  for (const auto& [folder, name] : {std::pair{"cat_horse", "yang2020 cat -> horse"},
                                     std::pair{"rabbit12-15", "yang2020 rabbit12 -> rabbit15"}}) {
    const std::string dir = yang + folder + "/";
    const std::string a = dir + "input0.obj", b = dir + "input1.obj", la = dir + "landmarks0.txt",
                      lb = dir + "landmarks1.txt";
    pairs.push_back({std::string(name) + " (make-layout)", {a, b, la, lb}, [=] {
                       return with_decimated_layout(embed::read_polygon_soup(a), la, embed::read_polygon_soup(b), lb);
                     }});
  }
  const std::string spot = data + "/github-patr-schm-surface-maps/data/meshes/spot/";
  const std::string mesh = spot + "spot.obj", landmarks = spot + "spot_shrec07.pinned";
  MapPair deformed{"spot -> spot_1 (make-collection, make-layout)", {mesh, landmarks}, [=] {
                     // make-collection's copy k is smooth_deformation(mesh, seed + k); seed 1, k = 1.
                     const embed::PolygonSoup a = embed::read_polygon_soup(mesh);
                     embed::PolygonSoup b = embed::shapes::smooth_deformation(a, 2, 1.0);
                     b.source = "spot_1 (make-collection)";
                     return with_decimated_layout(a, landmarks, std::move(b), landmarks);
                   }};
  deformed.same_vertices = true;
  pairs.push_back(std::move(deformed));
  return pairs;
}

}  // namespace bench
