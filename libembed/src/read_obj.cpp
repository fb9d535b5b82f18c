// Wavefront OBJ reader.
#include "mesh_reader.hpp"

namespace embed::detail {

void read_obj(const std::string& path, const std::string& data, PolygonSoup& soup) {
  TextCursor cur(data.data(), data.data() + data.size(), true);
  // Faces whose positive indices point past the vertices read so far; checked
  // once the whole file is read, since OBJ readers commonly allow this.
  struct Forward {
    std::size_t face;
    long line;
  };
  std::vector<Forward> forward;
  // Normals are optional shading data: any problem with them (a corner
  // without one, a malformed record or index) drops them all, as a reader
  // that ignores them would, rather than refusing the geometry.
  bool keep_normals = true;
  std::vector<Eigen::Vector3d> normals;
  std::vector<int> corner_normal;  ///< per face corner so far, 0-based (may point forward)
  auto drop_normals = [&] {
    keep_normals = false;
    normals = {};
    corner_normal = {};
  };
  while (!cur.at_end()) {
    const long line = cur.line();
    const std::string_view keyword = cur.token_on_line();
    if (keyword == "v") {
      double c[3];
      for (double& x : c) {
        const std::string_view t = cur.token_on_line();
        if (t.empty()) fail_line(path, line, "vertex " + std::to_string(soup.points.size()) + " needs 3 coordinates");
        if (!parse_double(t, x)) fail_line(path, line, "invalid number " + excerpt(t));
      }
      if (!all_finite(c)) fail_line(path, line, non_finite(soup.points.size()));
      if (soup.points.size() >= static_cast<std::size_t>(INT_MAX)) fail_line(path, line, "too many vertices");
      soup.points.emplace_back(c[0], c[1], c[2]);
    } else if (keyword == "vn" && keep_normals) {
      double c[3];
      bool valid = true;
      for (double& x : c) valid = valid && parse_double(cur.token_on_line(), x);
      if (valid && all_finite(c) && normals.size() < static_cast<std::size_t>(INT_MAX))
        normals.emplace_back(c[0], c[1], c[2]);
      else
        drop_normals();
    } else if (keyword == "f") {
      const long long defined = static_cast<long long>(soup.points.size());
      std::vector<int>& face = soup.faces.emplace_back();
      bool refers_forward = false;
      for (std::string_view t = cur.token_on_line(); !t.empty(); t = cur.token_on_line()) {
        const std::size_t slash = t.find('/');
        const std::string_view number = t.substr(0, slash);
        long long i = 0;
        if (!parse_int(number, i)) fail_line(path, line, "invalid face index " + excerpt(t));
        if (i > 0) {
          if (i > INT_MAX) fail_line(path, line, "face index " + std::to_string(i) + " out of range");
          refers_forward |= i > defined;
          face.push_back(static_cast<int>(i - 1));
        } else if (i < 0) {
          if (i < -defined)
            fail_line(path, line,
                      "face index " + std::to_string(i) + " out of range (" + std::to_string(defined) +
                          " vertices defined before this line)");
          face.push_back(static_cast<int>(defined + i));
        } else {
          fail_line(path, line, "face index 0 is invalid (OBJ indices start at 1)");
        }
        if (!keep_normals) continue;
        // a/t/n or a//n: the normal is the third field; positive indices
        // may point forward, negative ones are relative to the normals so far.
        const std::size_t second = slash == std::string_view::npos ? slash : t.find('/', slash + 1);
        long long n = 0;
        if (second == std::string_view::npos || !parse_int(t.substr(second + 1), n) || n == 0 ||
            n < -static_cast<long long>(normals.size()) || n > INT_MAX)
          drop_normals();
        else
          corner_normal.push_back(static_cast<int>(n > 0 ? n - 1 : static_cast<long long>(normals.size()) + n));
      }
      if (face.size() < 3)
        fail_line(path, line, "face has " + std::to_string(face.size()) + " vertices (at least 3 needed)");
      if (refers_forward) forward.push_back({soup.faces.size() - 1, line});
    }
    // Anything else (vt, o, g, s, usemtl, mtllib, l, ...) is not geometry we need.
    cur.next_line();
  }
  const std::size_t n = soup.points.size();
  for (const Forward& f : forward)
    for (int i : soup.faces[f.face])
      if (static_cast<std::size_t>(i) >= n)
        fail_line(path, f.line,
                  "face index " + std::to_string(i + 1) + " out of range (file has " + std::to_string(n) +
                      " vertices)");
  if (keep_normals && !soup.faces.empty() &&
      std::all_of(corner_normal.begin(), corner_normal.end(),
                  [&](int i) { return i >= 0 && static_cast<std::size_t>(i) < normals.size(); })) {
    soup.corner_normals.reserve(corner_normal.size());
    for (int i : corner_normal) soup.corner_normals.push_back(normals[i]);
  }
}

}  // namespace embed::detail
