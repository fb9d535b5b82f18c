// The map file: a header, then one line per vertex and direction:
//   crossparam-map 1
//   a <vertices> <faces>
//   b <vertices> <faces>
//   a_to_b
//   <face> <b0> <b1> <b2>        (one per vertex of A; face -1: not mapped)
//   b_to_a
//   <face> <b0> <b1> <b2>        (one per vertex of B)
#include "map/surface_map.hpp"

#include "embed/errors.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <locale>
#include <sstream>

namespace map {

namespace {

void write_points(std::ostream& out, const VertexMap& m) {
  for (const auto& p : m.image)
    out << p.face << ' ' << p.barycentric[0] << ' ' << p.barycentric[1] << ' ' << p.barycentric[2] << '\n';
}

class Reader {
public:
  explicit Reader(const std::string& path) : path_(path), in_(path) {
    if (!in_) throw embed::InputError(path + ": cannot open");
    in_.imbue(std::locale::classic());
  }
  std::istringstream line() {
    std::string text;
    ++line_;
    if (!std::getline(in_, text)) fail("unexpected end of file (truncated?)");
    std::istringstream s(text);
    s.imbue(std::locale::classic());
    return s;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw embed::InputError(path_ + ": line " + std::to_string(line_) + ": " + what);
  }
  void expect(const std::string& word) {
    auto s = line();
    std::string w;
    if (!(s >> w) || w != word) fail("expected '" + word + "'");
  }
  std::pair<long, long> counts(const std::string& tag) {
    auto s = line();
    std::string w;
    long v, f;
    if (!(s >> w >> v >> f) || w != tag || v < 0 || f < 0 || v > 100'000'000 || f > 200'000'000)
      fail("expected '" + tag + " <vertices> <faces>'");
    return {v, f};
  }
  VertexMap points(long count, long faces) {
    VertexMap m;
    // The header's count is not trusted with memory before the lines exist.
    m.image.reserve(static_cast<size_t>(std::min<long>(count, 1 << 20)));
    for (long i = 0; i < count; ++i) {
      SurfacePoint p;
      auto s = line();
      if (!(s >> p.face >> p.barycentric[0] >> p.barycentric[1] >> p.barycentric[2]))
        fail("expected '<face> <b0> <b1> <b2>'");
      if (p.face < -1 || p.face >= faces) fail("face " + std::to_string(p.face) + " out of range");
      // Face -1: a vertex outside every patch of a disk layout.
      if (p.face >= 0 && (!p.barycentric.allFinite() || p.barycentric.minCoeff() < -1e-9 ||
                          std::abs(p.barycentric.sum() - 1) > 1e-6))
        fail("barycentric coordinates must be non-negative and sum to 1");
      m.image.push_back(p);
    }
    return m;
  }

private:
  std::string path_;
  std::ifstream in_;
  long line_ = 0;
};

}  // namespace

void write_map(const std::string& path, const CrossParameterization& map, int a_faces, int b_faces) {
  std::ofstream out(path);
  out.imbue(std::locale::classic());
  out.precision(17);
  out << "crossparam-map 1\n";
  out << "a " << map.a_to_b.image.size() << ' ' << a_faces << '\n';
  out << "b " << map.b_to_a.image.size() << ' ' << b_faces << '\n';
  out << "a_to_b\n";
  write_points(out, map.a_to_b);
  out << "b_to_a\n";
  write_points(out, map.b_to_a);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

CrossParameterization read_map(const std::string& path) {
  Reader r(path);
  {
    auto s = r.line();
    std::string magic;
    int version;
    if (!(s >> magic >> version) || magic != "crossparam-map" || version != 1) r.fail("not a crossparam-map 1 file");
  }
  const auto [a_vertices, a_faces] = r.counts("a");
  const auto [b_vertices, b_faces] = r.counts("b");
  CrossParameterization map;
  r.expect("a_to_b");
  map.a_to_b = r.points(a_vertices, b_faces);
  r.expect("b_to_a");
  map.b_to_a = r.points(b_vertices, a_faces);
  return map;
}

}  // namespace map
