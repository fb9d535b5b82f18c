// STL (ascii and binary) reader.
#include "mesh_reader.hpp"

namespace embed::detail {

namespace {

/// Merges corners with identical coordinates into one vertex (STL stores each
/// triangle's corners separately). -0.0 and +0.0 count as the same position.
class CornerMerger {
public:
  explicit CornerMerger(PolygonSoup& soup, std::size_t expected_vertices) : soup_(soup) {
    index_.reserve(expected_vertices);
  }
  int add(double x, double y, double z) {
    const Key key{bits(x), bits(y), bits(z)};
    const auto [it, inserted] = index_.try_emplace(key, static_cast<int>(soup_.points.size()));
    if (inserted) {
      if (soup_.points.size() >= static_cast<std::size_t>(INT_MAX)) fail(soup_.source, "too many vertices");
      soup_.points.emplace_back(x, y, z);
    }
    return it->second;
  }

private:
  struct Key {
    u64 x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct KeyHash {
    static u64 mix(u64 v) {  // splitmix64 finaliser
      v ^= v >> 30;
      v *= 0xbf58476d1ce4e5b9ull;
      v ^= v >> 27;
      v *= 0x94d049bb133111ebull;
      return v ^ (v >> 31);
    }
    std::size_t operator()(const Key& k) const {
      return static_cast<std::size_t>(mix(k.x ^ mix(k.y ^ mix(k.z))));
    }
  };
  static u64 bits(double v) {
    v += 0.0;  // -0.0 becomes +0.0
    u64 b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  }
  PolygonSoup& soup_;
  std::unordered_map<Key, int, KeyHash> index_;
};

void read_stl_binary(const std::string& path, const std::string& data, PolygonSoup& soup) {
  const auto* b = reinterpret_cast<const unsigned char*>(data.data());
  auto le32 = [](const unsigned char* p) {
    return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
           static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
  };
  if (data.size() < 84)
    fail(path, "too short for a binary STL (" + std::to_string(data.size()) + " bytes, the header alone is 84)");
  const u64 count = le32(b + 80);
  const u64 room = (data.size() - 84) / 50;
  if (count > room)
    fail(path, "binary STL header declares " + std::to_string(count) + " triangles but the file holds only " +
                   std::to_string(room));
  if (count == 0) fail(path, "contains no faces");
  CornerMerger merger(soup, static_cast<std::size_t>(count) / 2 + 3);
  soup.faces.reserve(static_cast<std::size_t>(count));
  for (u64 t = 0; t < count; ++t) {
    const unsigned char* p = b + 84 + 50 * t + 12;  // skip the normal
    std::vector<int> face(3);
    for (int c = 0; c < 3; ++c) {
      double xyz[3];
      for (int d = 0; d < 3; ++d) {
        const std::uint32_t u = le32(p + 12 * c + 4 * d);
        float f;
        std::memcpy(&f, &u, sizeof f);
        xyz[d] = f;
      }
      if (!all_finite(xyz))
        fail(path, "triangle " + std::to_string(t) + " corner " + std::to_string(c) + " has a non-finite coordinate");
      face[c] = merger.add(xyz[0], xyz[1], xyz[2]);
    }
    soup.faces.push_back(std::move(face));
  }
}

void read_stl_ascii(const std::string& path, const std::string& data, PolygonSoup& soup) {
  TextCursor cur(data.data(), data.data() + data.size(), false);
  // An ASCII facet takes well over 100 bytes; this only sizes the hash table.
  CornerMerger merger(soup, data.size() / 200 + 3);
  auto expect = [&](std::string_view word) {
    const std::string_view t = cur.token();
    if (!iequals(t, word))
      fail_line(path, cur.line(), "expected '" + std::string(word) + "', found " + excerpt(t));
  };
  auto number = [&]() {
    const std::string_view t = cur.token();
    double v = 0.0;
    if (!parse_double(t, v)) fail_line(path, cur.line(), "invalid number " + excerpt(t));
    return v;
  };
  for (std::string_view t = cur.token(); !t.empty(); t = cur.token()) {
    if (iequals(t, "solid") || iequals(t, "endsolid")) {
      cur.skip_to_eol();  // the solid's name
      continue;
    }
    if (!iequals(t, "facet")) fail_line(path, cur.line(), "expected 'facet', found " + excerpt(t));
    expect("normal");
    for (int k = 0; k < 3; ++k) number();  // normals are recomputed downstream
    expect("outer");
    expect("loop");
    const std::size_t facet = soup.faces.size();
    std::vector<int>& face = soup.faces.emplace_back();
    for (;;) {
      const std::string_view w = cur.token();
      if (iequals(w, "endloop")) break;
      if (!iequals(w, "vertex")) fail_line(path, cur.line(), "expected 'vertex' or 'endloop', found " + excerpt(w));
      double xyz[3];
      for (double& x : xyz) x = number();
      if (!all_finite(xyz))
        fail_line(path, cur.line(),
                  "facet " + std::to_string(facet) + " corner " + std::to_string(face.size()) +
                      " has a non-finite coordinate");
      face.push_back(merger.add(xyz[0], xyz[1], xyz[2]));
    }
    if (face.size() < 3)
      fail_line(path, cur.line(),
                "facet " + std::to_string(facet) + " has " + std::to_string(face.size()) +
                    " vertices (at least 3 needed)");
    expect("endfacet");
  }
}

}  // namespace

void read_stl(const std::string& path, const std::string& data, PolygonSoup& soup) {
  // Binary files may also start with "solid"; the size decides (84 + 50 n).
  // An ASCII STL never holds a zero byte, which settles truncated binaries.
  std::size_t start = 0;
  while (start < data.size() && (is_blank(data[start]) || data[start] == '\n')) ++start;
  const bool starts_solid = data.size() - start >= 5 && iequals(std::string_view(data).substr(start, 5), "solid");
  bool size_matches = false;
  if (data.size() >= 84) {
    const auto* b = reinterpret_cast<const unsigned char*>(data.data()) + 80;
    const u64 count = static_cast<u64>(b[0]) | static_cast<u64>(b[1]) << 8 | static_cast<u64>(b[2]) << 16 |
                      static_cast<u64>(b[3]) << 24;
    size_matches = 84 + 50 * count == data.size();
  }
  const bool has_zero_byte = std::memchr(data.data(), 0, data.size()) != nullptr;
  if (starts_solid && !size_matches && !has_zero_byte) read_stl_ascii(path, data, soup);
  else read_stl_binary(path, data, soup);
}


}  // namespace embed::detail
