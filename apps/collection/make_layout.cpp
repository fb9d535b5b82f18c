// make-layout: a layout template from a mesh and its landmarks, by
// constrained halfedge-collapse decimation (paper Sec. 5.2).
// Thin by design: parse, call libembed, write.
#include "io/embedding_cli.hpp"
#include "io/report_errors.hpp"

#include "embed/errors.hpp"
#include "io/atomic_output.hpp"
#include "io/obj_writer.hpp"
#include "embed/landmarks.hpp"
#include "embed/layout_decimation.hpp"
#include "embed/polygon_soup.hpp"
#include "embed/refinable_mesh.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <filesystem>
#include <iostream>

namespace {

enum ExitCode { kOk = 0, kUsage = 1, kInvalidInput = 2, kInternal = 4 };

const char* kDescription = R"(Make a layout template from a mesh and its landmarks.

MESH (a manifold triangle mesh: OBJ, OFF, PLY, STL) is decimated by halfedge
collapses until only the landmark vertices remain. Every collapse keeps the
link condition, so the result is a manifold triangle layout of the mesh's
genus, oriented like the mesh. While possible, each collapse also leaves the
changed triangles facing the way the surface does at their corners; when no
such collapse is left (coarse triangles spanning fingers or ears), the best
other one is made and counted, and the layout triangles that face against
the surface are reported. Layout vertex i is landmark i, so
the same landmark file (or files in the same order on other models) goes with
it to `embed`, `quadmesh` or `embed-collection`.

LANDMARKS: one 0-based vertex index per line ('id', 'id x y z' as in SHREC
.vts files, or 'lk id'), or a mesh file (.obj .off .ply .stl) whose vertex
positions are snapped to the nearest mesh vertices.

Exit codes: 0 ok, 1 usage error, 2 invalid input (including landmarks too few
for the genus, or a decimation that gets stuck), 4 internal error.

Example:
  make-layout sphere.obj sphere.vts --out sphere_layout.obj
)";

}  // namespace

int main(int argc, char** argv) {
  const auto t_start = std::chrono::steady_clock::now();
  CLI::App app{kDescription, "make-layout"};
  std::string mesh_path, landmarks_path, out_path = "layout.obj";
  app.add_option("mesh", mesh_path, "triangle mesh")->required();
  app.add_option("landmarks", landmarks_path, "landmark file")->required();
  app.add_option("--out", out_path, "layout OBJ to write")->default_val("layout.obj");
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  if (const auto exit_code = apps::parse_command_line(app, argc, argv)) return *exit_code;
  const std::filesystem::path out(out_path);
  if (out.filename().empty() || std::filesystem::is_directory(out)) {
    std::cerr << "error: --out '" << out_path << "' must name a file\n";
    return kUsage;
  }
  // One file beside whatever the folder holds: staged and merged in.
  std::unique_ptr<io::AtomicOutputDir> staged;
  try {
    staged = std::make_unique<io::AtomicOutputDir>(out.has_parent_path() ? out.parent_path() : ".");
  } catch (const std::exception& e) {
    std::cerr << "error: cannot write to --out '" << out_path << "': " << e.what() << '\n';
    return kUsage;
  }
  return apps::report_errors([&]() -> int {
    const embed::PolygonSoup mesh = embed::read_polygon_soup(mesh_path);
    const embed::SurfaceTopology topology = embed::check_decimation_input(mesh);
    const std::vector<int> landmarks = embed::read_landmarks(landmarks_path, embed::RefinableMesh(mesh));
    const embed::LayoutDecimationResult result = embed::decimate_to_landmarks(mesh, landmarks);

    io::write_obj(staged->file(out.filename().string()).string(),
                         {result.layout.points, result.layout.faces, {}, {}});
    staged->commit();
    if (!quiet) {
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
      const auto& t = result.topology;
      std::cout << "layout: " << t.num_vertices << " vertices, " << t.num_edges << " edges, " << t.num_faces
                << " triangles, " << (t.is_closed() ? "closed, genus " + std::to_string(t.genus()) : "disk")
                << " (mesh: " << topology.num_vertices << " vertices), " << result.collapses << " collapses ("
                << result.unoriented_collapses << " without the orientation test, " << result.flips
                << " edge flips), " << result.delaunay_flips << " Delaunay flips, " << seconds << " s\n";
      if (result.opposed_triangles > 0)
        std::cout << "note: " << result.opposed_triangles
                  << " layout triangles face against the surface normals at their corners\n";
      std::cout << "wrote " << out_path << '\n';
    }
    return kOk;
  });
}
