#include "suite.hpp"

#include "embed/shapes.hpp"

#include <filesystem>

namespace bench {

embed::Problem from_files(const std::string& target, const std::string& layout, const std::string& landmarks,
                          bool fit) {
  embed::ProblemOptions o;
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

std::vector<Case> suite(const std::string& data) {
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
    cases.push_back({name, [=] { return from_files(t, l, lm, fit); }});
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

}  // namespace bench
