// make-collection: a synthetic shape collection, one mesh under random smooth
// deformations with corresponding landmarks, for embed-collection.
// Thin by design: parse, call libembed, write.
#include "io/report_errors.hpp"

#include "embed/errors.hpp"
#include "io/atomic_output.hpp"
#include "io/obj_writer.hpp"
#include "jitter/landmark_walk.hpp"
#include "embed/landmarks.hpp"
#include "embed/layout_decimation.hpp"
#include "embed/polygon_soup.hpp"
#include "embed/refinable_mesh.hpp"
#include "embed/shapes.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>

namespace {

enum ExitCode { kOk = 0, kUsage = 1, kInvalidInput = 2, kInternal = 4 };

const char* kDescription = R"(Make a synthetic shape collection from one mesh.

Writes --count copies of MESH, each moved by a random smooth deformation of
space (seeded: a rotation with anisotropic scaling and four Gaussian bumps, a
diffeomorphism of space for --strength <= 1, so on a fine mesh no copy
intersects itself or turns a triangle over), with the same connectivity, so
the landmarks of MESH
correspond on every copy (with --landmark-noise H, each landmark of copies
1.. walks H random edges from there, like annotations by different hands):
  DIR/models/NAME_K.obj       copy K (K = 0 is MESH itself)
  DIR/landmarks/NAME_K.txt    its landmarks (vertex ids)
A layout for the collection comes from `make-layout` on copy 0; then
`embed-collection --models-dir DIR/models --landmarks-dir DIR/landmarks`.

Exit codes: 0 ok, 1 usage error (also a non-empty DIR/models or DIR/landmarks),
2 invalid input, 4 internal error.
)";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "make-collection"};
  std::string mesh_path, landmarks_path, out_dir = "collection";
  int count = 10;
  std::uint64_t seed = 1;
  double strength = 1.0;
  int landmark_noise = 0;
  app.add_option("mesh", mesh_path, "triangle mesh")->required();
  app.add_option("landmarks", landmarks_path, "its landmarks (ids, or a mesh whose vertices are snapped)")->required();
  app.add_option("--count", count, "models in the collection")->check(CLI::Range(1, 100000))->default_val(10);
  app.add_option("--seed", seed, "seed of the first deformation (copy K uses seed + K)")->default_val(1);
  app.add_option("--strength", strength, "deformation strength, 0..1")->check(CLI::Range(0.0, 1.0))->default_val(1.0);
  app.add_option("--landmark-noise", landmark_noise,
                 "edges each landmark of copies 1.. walks at random (annotation noise; 0 = exact correspondence)")
      ->check(CLI::Range(0, 1000))
      ->default_val(0);
  app.add_option("--out", out_dir, "output directory")->default_val("collection");
  if (const auto exit_code = apps::parse_command_line(app, argc, argv)) return *exit_code;
  // Leftovers of another collection would join this one unnoticed.
  for (const char* sub : {"models", "landmarks"}) {
    std::error_code ec;
    const auto dir = std::filesystem::path(out_dir) / sub;
    if (std::filesystem::exists(dir, ec) && !std::filesystem::is_empty(dir, ec)) {
      std::cerr << "error: " << dir.string() << " is not empty; give a new --out\n";
      return kUsage;
    }
  }
  return apps::report_errors([&]() -> int {
    const embed::PolygonSoup mesh = embed::read_polygon_soup(mesh_path);
    embed::check_decimation_input(mesh);
    const embed::RefinableMesh connectivity(mesh);
    const std::vector<int> landmarks = embed::read_landmarks(landmarks_path, connectivity);
    const std::string name = std::filesystem::path(mesh_path).stem().string();
    io::AtomicOutputDir models(std::filesystem::path(out_dir) / "models");
    io::AtomicOutputDir landmark_files(std::filesystem::path(out_dir) / "landmarks");
    for (int k = 0; k < count; ++k) {
      const std::string model = name + "_" + std::to_string(k);
      const embed::PolygonSoup copy = k == 0 ? mesh : embed::shapes::smooth_deformation(mesh, seed + k, strength);
      io::write_obj(models.file(model + ".obj").string(), {copy.points, copy.faces, {}, {}});
      std::vector<int> ids_k = landmarks;
      if (k > 0 && landmark_noise > 0) {
        jitter::LandmarkWalkOptions walk;
        walk.seed = seed + k;
        walk.steps = 1;
        walk.hops_per_step = landmark_noise;
        ids_k = jitter::walk_landmarks(connectivity, landmarks, walk).steps.back().landmarks;
      }
      std::ofstream ids(landmark_files.file(model + ".txt"));
      for (int v : ids_k) ids << v << '\n';
      if (!ids) throw std::runtime_error("cannot write the landmarks of " + model);
    }
    models.commit();
    landmark_files.commit();
    std::cout << "wrote " << count << " models with " << landmarks.size() << " landmarks each to " << out_dir << "/\n";
    return kOk;
  });
}
