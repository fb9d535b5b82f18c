#include "embed/embedding_file.hpp"

#include "embed/errors.hpp"
#include "text.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace embed {

namespace {
constexpr const char* kMagic = "layout-embedding";
constexpr int kVersion = 1;
}  // namespace

void write_embedding(std::ostream& out, const Embedding& embedding) {
  const RefinableMesh& mesh = embedding.mesh();
  const LayoutMesh& layout = embedding.layout();
  out << kMagic << ' ' << kVersion << '\n';
  out << "target_vertices " << mesh.num_original_vertices() << '\n';
  out << "layout " << layout.n_vertices() << ' ' << layout.n_edges() << '\n';
  for (int l_v = 0; l_v < static_cast<int>(layout.n_vertices()); ++l_v)
    out << "landmark " << l_v << ' ' << embedding.landmark(l_v) << '\n';
  for (int v = mesh.num_original_vertices(); v < mesh.num_vertices(); ++v) {
    const auto ends = mesh.split_endpoints(v);
    out << "split " << v << ' ' << ends[0] << ' ' << ends[1] << '\n';
  }
  for (int l_e : embedding.insertion_sequence()) {
    const auto& p = embedding.path(l_e);
    out << "path " << l_e << ' ' << p.size();
    for (int v : p) out << ' ' << v;
    out << '\n';
  }
}

void write_embedding(const std::string& path, const Embedding& embedding) {
  std::ofstream out(path);
  write_embedding(out, embedding);
  if (!out) throw std::runtime_error(path + ": cannot write embedding");
}

Embedding read_embedding(const std::string& path, const LayoutMesh& layout, const RefinableMesh& target) {
  detail::require_regular_file(path);
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open embedding file");
  int line_no = 0;
  auto fail = [&](const std::string& problem) -> InputError {
    return InputError(path + ": line " + std::to_string(line_no) + ": " + problem);
  };
  std::string line;
  auto next_line = [&](std::istringstream& tokens) {
    while (std::getline(in, line)) {
      ++line_no;
      if (line.empty() || line[0] == '#') continue;
      tokens = std::istringstream(line);
      return true;
    }
    return false;
  };
  std::istringstream tokens;
  std::string word;
  int version = 0;
  if (!next_line(tokens) || !(tokens >> word >> version) || word != kMagic)
    throw fail("not a layout-embedding file");
  if (version != kVersion) throw fail("unsupported version " + std::to_string(version));
  int num_target = 0, num_lv = 0, num_le = 0;
  if (!next_line(tokens) || !(tokens >> word >> num_target) || word != "target_vertices")
    throw fail("expected 'target_vertices N'");
  if (num_target != target.num_vertices())
    throw fail("written for a target with " + std::to_string(num_target) + " vertices, this one has " +
               std::to_string(target.num_vertices()));
  if (!next_line(tokens) || !(tokens >> word >> num_lv >> num_le) || word != "layout")
    throw fail("expected 'layout V E'");
  if (num_lv != static_cast<int>(layout.n_vertices()) || num_le != static_cast<int>(layout.n_edges()))
    throw fail("written for a layout with " + std::to_string(num_lv) + " vertices and " +
               std::to_string(num_le) + " edges");
  std::vector<int> landmarks(num_lv, -1);
  for (int i = 0; i < num_lv; ++i) {
    int l_v = -1, t_v = -1;
    if (!next_line(tokens) || !(tokens >> word >> l_v >> t_v) || word != "landmark")
      throw fail("expected 'landmark l_v t_v'");
    if (l_v != i || t_v < 0 || t_v >= num_target) throw fail("landmark out of range or out of order");
    landmarks[i] = t_v;
    if (target.is_boundary_vertex(t_v)) throw fail("landmark on the target boundary");
  }
  {
    std::vector<int> sorted = landmarks;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
      throw InputError(path + ": two layout vertices share a landmark");
  }
  std::vector<std::array<int, 2>> splits;
  std::vector<std::pair<int, std::vector<int>>> paths;
  while (next_line(tokens)) {
    if (!(tokens >> word)) continue;  // blank line
    if (word == "split") {
      int v, a, b;
      if (!(tokens >> v >> a >> b)) throw fail("expected 'split v a b'");
      if (v != num_target + static_cast<int>(splits.size()) || a < 0 || b < 0 || a >= v || b >= v)
        throw fail("split vertices must be numbered consecutively after older vertices");
      splits.push_back({a, b});
    } else if (word == "path") {
      int l_e, n;
      if (!(tokens >> l_e >> n) || l_e < 0 || l_e >= num_le || n < 2 ||
          n > num_target + static_cast<int>(splits.size()))
        throw fail("expected 'path l_e n v0 .. v(n-1)'");
      std::vector<int> vertices(n);
      for (int& v : vertices)
        if (!(tokens >> v) || v < 0 || v >= num_target + static_cast<int>(splits.size()))
          throw fail("path vertex missing or out of range");
      paths.push_back({l_e, std::move(vertices)});
    } else {
      throw fail("unknown record " + detail::excerpt(word));
    }
  }

  Embedding embedding(layout, target, landmarks);
  for (const auto& [l_e, vertices] : paths) {
    if (embedding.is_embedded(l_e)) throw InputError(path + ": layout edge " + std::to_string(l_e) + " has two paths");
    // Vertices beyond the current mesh are this path's splits, in order;
    // each is the midpoint of an edge of the mesh before this insertion.
    VirtualPath virtual_path;
    const int existing = embedding.mesh().num_vertices();
    int next_new = existing;
    for (int v : vertices) {
      if (v < existing) {
        virtual_path.nodes.push_back(VirtualNode::of_vertex(v));
        continue;
      }
      if (v != next_new++)
        throw InputError(path + ": path of layout edge " + std::to_string(l_e) +
                         " uses split vertex " + std::to_string(v) + " out of order");
      const auto& ends = splits[v - num_target];
      if (ends[0] >= existing || ends[1] >= existing)
        throw InputError(path + ": split vertex " + std::to_string(v) +
                         " lies on an edge that does not exist yet");
      const int h = embedding.mesh().find_halfedge(ends[0], ends[1]);
      if (h == RefinableMesh::kInvalid || embedding.mesh().is_boundary_edge(RefinableMesh::edge_of(h)))
        throw InputError(path + ": split vertex " + std::to_string(v) + " lies on no interior edge (" +
                         std::to_string(ends[0]) + ", " + std::to_string(ends[1]) + ")");
      virtual_path.nodes.push_back(VirtualNode::of_edge(RefinableMesh::edge_of(h)));
    }
    if (!embedding.is_valid_path(l_e, virtual_path))
      throw InputError(path + ": path of layout edge " + std::to_string(l_e) +
                       " is not a valid insertion (wrong endpoints, crossing or wrong cyclic order)");
    embedding.insert_path(l_e, virtual_path);
  }
  if (embedding.mesh().num_splits() != static_cast<int>(splits.size()))
    throw InputError(path + ": " + std::to_string(splits.size()) + " splits listed but paths use " +
                     std::to_string(embedding.mesh().num_splits()));
  return embedding;
}

}  // namespace embed
