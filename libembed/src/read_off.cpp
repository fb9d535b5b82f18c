// OFF (also SHREC headers with a non-zero edge count) reader.
#include "mesh_reader.hpp"

namespace embed::detail {

void read_off(const std::string& path, const std::string& data, PolygonSoup& soup) {
  TextCursor cur(data.data(), data.data() + data.size(), true);
  std::string_view t = cur.token();
  if (t.empty()) fail(path, "contains no faces (no OFF header)");
  long long count = 0;
  std::string_view pending;  // a count token already read
  if (t.size() >= 3 && t.substr(t.size() - 3) == "OFF") {
    // [ST][C][N][4][n]OFF: texture coordinates, colours, normals or a 4th
    // coordinate follow x y z on each vertex line and are ignored.
    std::string_view prefix = t.substr(0, t.size() - 3);
    bool has_dimension = false;
    for (std::string_view part : {"ST", "C", "N", "4", "n"})
      if (prefix.substr(0, part.size()) == part) {
        prefix.remove_prefix(part.size());
        has_dimension = part == "n";
      }
    if (!prefix.empty()) fail_line(path, cur.line(), "unknown OFF header " + excerpt(t));
    pending = cur.token_on_line();
    if (pending == "BINARY") fail_line(path, cur.line(), "binary OFF is not supported");
    if (has_dimension) {
      const std::string_view d = pending.empty() ? cur.token() : pending;
      pending = {};
      if (!parse_int(d, count) || count < 3)
        fail_line(path, cur.line(), "nOFF dimension " + excerpt(d) + " is not supported (need at least 3)");
    }
  } else if (parse_int(t, count)) {
    pending = t;  // no header keyword: the file starts with its counts
  } else {
    fail_line(path, cur.line(), "expected an OFF header, found " + excerpt(t));
  }
  long long counts[2];
  const char* names[2] = {"vertex", "face"};
  for (int k = 0; k < 2; ++k) {
    const std::string_view c = pending.empty() ? cur.token() : pending;
    pending = {};
    if (!parse_int(c, counts[k]) || counts[k] < 0 || counts[k] > INT_MAX)
      fail_line(path, cur.line(), std::string("invalid ") + names[k] + " count " + excerpt(c));
  }
  const long counts_line = cur.line();
  cur.next_line();  // the edge count (non-zero in SHREC files) is not needed
  const int nv = static_cast<int>(counts[0]);
  const int nf = static_cast<int>(counts[1]);
  if (nv == 0 || nf == 0) fail(path, "contains no faces");
  // Shortest records are "0 0 0\n" and "3 0 0 0\n"; the last may lack '\n'.
  const u64 needed = 6ull * static_cast<u64>(nv) + 8ull * static_cast<u64>(nf);
  if (needed > cur.remaining() + 1)
    fail_line(path, counts_line,
              "header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                  " faces, more than the remaining " + std::to_string(cur.remaining()) +
                  " bytes of the file can hold");
  soup.points.reserve(nv);
  soup.faces.reserve(nf);
  for (int i = 0; i < nv; ++i) {
    if (cur.at_end())
      fail(path, "file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
    const long line = cur.line();
    double c[3];
    for (double& x : c) {
      const std::string_view v = cur.token_on_line();
      if (v.empty()) fail_line(path, line, "vertex " + std::to_string(i) + " has fewer than 3 coordinates");
      if (!parse_double(v, x)) fail_line(path, line, "invalid number " + excerpt(v));
    }
    if (!all_finite(c)) fail_line(path, line, non_finite(i));
    soup.points.emplace_back(c[0], c[1], c[2]);
    cur.next_line();
  }
  for (int f = 0; f < nf; ++f) {
    if (cur.at_end()) fail(path, "file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    const long line = cur.line();
    const std::string_view s = cur.token_on_line();
    long long n = 0;
    if (!parse_int(s, n)) fail_line(path, line, "invalid vertex count " + excerpt(s) + " for face " + std::to_string(f));
    if (n < 3)
      fail_line(path, line, "face " + std::to_string(f) + " has " + std::to_string(n) + " vertices (at least 3 needed)");
    std::vector<int>& face = soup.faces.emplace_back();
    if (n <= 64) face.reserve(static_cast<std::size_t>(n));
    for (long long j = 0; j < n; ++j) {
      const std::string_view v = cur.token_on_line();
      if (v.empty())
        fail_line(path, line,
                  "face " + std::to_string(f) + " lists " + std::to_string(n) + " vertices but only " +
                      std::to_string(j) + " indices follow");
      long long i = 0;
      if (!parse_int(v, i)) fail_line(path, line, "invalid face index " + excerpt(v));
      if (i < 0 || i >= nv)
        fail_line(path, line,
                  "face index " + std::to_string(i) + " out of range (file has " + std::to_string(nv) + " vertices)");
      face.push_back(static_cast<int>(i));
    }
    cur.next_line();  // per-face colour values are ignored
  }
}


}  // namespace embed::detail
