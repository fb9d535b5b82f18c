// Wavefront OBJ reader.
#include "mesh_reader.hpp"

namespace embed::detail {

void read_obj(const std::string& path, const std::string& data, PolygonSoup& soup) {
  TextCursor cur(data.data(), data.data() + data.size(), true);
  // Faces whose positive indices point past the vertices (or normals) read
  // so far; checked once the whole file is read, since OBJ readers commonly
  // allow this.
  struct Forward {
    std::size_t face;
    std::size_t first_corner;  ///< of the face in corner_normal
    long line;
  };
  std::vector<Forward> forward;
  std::vector<Eigen::Vector3d> normals;
  // The normal index of each face corner, in the order of the faces (-1: none named).
  std::vector<int> corner_normal;
  bool every_corner_has_normal = true;
  // An index of a `v` or `vn` record (`kind`: "face" or "normal", `records`
  // their plural; `token` the whole corner, for messages): 1-based, or
  // negative = relative to the `defined` records so far; -1 for an empty field.
  auto index_of = [&](std::string_view token, std::string_view field, long long defined, const std::string& kind,
                      const char* records, long line, bool& refers_forward) -> int {
    if (field.empty()) return -1;
    long long i = 0;
    if (!parse_int(field, i)) fail_line(path, line, "invalid " + kind + " index " + excerpt(token));
    if (i > 0) {
      if (i > INT_MAX) fail_line(path, line, kind + " index " + std::to_string(i) + " out of range");
      refers_forward |= i > defined;
      return static_cast<int>(i - 1);
    }
    if (i < 0) {
      if (-i > defined)
        fail_line(path, line,
                  kind + " index " + std::to_string(i) + " out of range (" + std::to_string(defined) + " " + records +
                      " defined before this line)");
      return static_cast<int>(defined + i);
    }
    fail_line(path, line, kind + " index 0 is invalid (OBJ indices start at 1)");
  };
  while (!cur.at_end()) {
    const long line = cur.line();
    const std::string_view keyword = cur.token_on_line();
    if (keyword == "v" || keyword == "vn") {
      const bool is_normal = keyword == "vn";
      const std::size_t index = is_normal ? normals.size() : soup.points.size();
      const std::string name = std::string(is_normal ? "normal " : "vertex ") + std::to_string(index);
      double c[3];
      for (double& x : c) {
        const std::string_view t = cur.token_on_line();
        if (t.empty()) fail_line(path, line, name + " needs 3 coordinates");
        if (!parse_double(t, x)) fail_line(path, line, "invalid number " + excerpt(t));
      }
      if (!all_finite(c))
        fail_line(path, line, is_normal ? name + " has a non-finite coordinate" : non_finite(index));
      if (index >= static_cast<std::size_t>(INT_MAX))
        fail_line(path, line, std::string("too many ") + (is_normal ? "normals" : "vertices"));
      (is_normal ? normals : soup.points).emplace_back(c[0], c[1], c[2]);
    } else if (keyword == "f") {
      std::vector<int>& face = soup.faces.emplace_back();
      const std::size_t first_corner = corner_normal.size();
      bool refers_forward = false;
      for (std::string_view t = cur.token_on_line(); !t.empty(); t = cur.token_on_line()) {
        const std::size_t slash = t.find('/');
        const std::string_view number = t.substr(0, slash);
        if (number.empty()) fail_line(path, line, "invalid face index " + excerpt(t));
        face.push_back(index_of(t, number, static_cast<long long>(soup.points.size()), "face", "vertices", line,
                                refers_forward));
        // a/t/n or a//n: the normal is the third field.
        const std::size_t second = slash == std::string_view::npos ? slash : t.find('/', slash + 1);
        const std::string_view n = second == std::string_view::npos ? std::string_view() : t.substr(second + 1);
        corner_normal.push_back(
            index_of(t, n, static_cast<long long>(normals.size()), "normal", "normals", line, refers_forward));
        every_corner_has_normal &= corner_normal.back() >= 0;
      }
      if (face.size() < 3)
        fail_line(path, line, "face has " + std::to_string(face.size()) + " vertices (at least 3 needed)");
      if (refers_forward) forward.push_back({soup.faces.size() - 1, first_corner, line});
    }
    // Anything else (vt, o, g, s, usemtl, mtllib, l, ...) is not geometry we need.
    cur.next_line();
  }
  const std::size_t n = soup.points.size();
  for (const Forward& f : forward) {
    for (int i : soup.faces[f.face])
      if (static_cast<std::size_t>(i) >= n)
        fail_line(path, f.line,
                  "face index " + std::to_string(i + 1) + " out of range (file has " + std::to_string(n) +
                      " vertices)");
    for (std::size_t k = 0; k < soup.faces[f.face].size(); ++k)
      if (const int i = corner_normal[f.first_corner + k]; i >= 0 && static_cast<std::size_t>(i) >= normals.size())
        fail_line(path, f.line,
                  "normal index " + std::to_string(i + 1) + " out of range (file has " +
                      std::to_string(normals.size()) + " normals)");
  }
  if (every_corner_has_normal && !soup.faces.empty()) {
    soup.corner_normals.reserve(corner_normal.size());
    for (int i : corner_normal) soup.corner_normals.push_back(normals[i]);
  }
}

}  // namespace embed::detail
