// PLY (ascii, binary little and big endian) reader.
#include "mesh_reader.hpp"

namespace embed::detail {

namespace {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool ply_type(std::string_view name, PlyType& type) {
  static const std::pair<std::string_view, PlyType> table[] = {
      {"char", PlyType::Int8},     {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},   {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  for (const auto& [n, t] : table)
    if (n == name) {
      type = t;
      return true;
    }
  return false;
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8: return 1;
    case PlyType::Int16:
    case PlyType::UInt16: return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 1;
}

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::UInt8;
  PlyType type = PlyType::Float32;
};

struct PlyElement {
  std::string name;
  u64 count = 0;
  std::vector<PlyProperty> props;
  long line = 0;
};

/// Binary body: every read is checked against the end of the buffer.
class PlyBinaryBody {
public:
  PlyBinaryBody(const std::string& path, const unsigned char* begin, const unsigned char* end, bool big_endian)
      : path_(path), p_(begin), end_(end), big_(big_endian) {}

  const std::string* element = nullptr;
  u64 index = 0;

  double scalar(PlyType t) {
    const std::size_t n = ply_size(t);
    need(n);
    u64 bits = 0;
    for (std::size_t k = 0; k < n; ++k) bits = (bits << 8) | p_[big_ ? k : n - 1 - k];
    p_ += n;
    switch (t) {
      case PlyType::Int8: return static_cast<double>(bits) - (bits >= 0x80u ? 0x100 : 0);
      case PlyType::UInt8:
      case PlyType::UInt16:
      case PlyType::UInt32: return static_cast<double>(bits);
      case PlyType::Int16: return static_cast<double>(bits) - (bits >= 0x8000u ? 0x10000 : 0);
      case PlyType::Int32: return static_cast<double>(bits) - (bits >= 0x80000000u ? 4294967296.0 : 0.0);
      case PlyType::Float32: {
        const auto b32 = static_cast<std::uint32_t>(bits);
        float f;
        std::memcpy(&f, &b32, sizeof f);
        return f;
      }
      case PlyType::Float64: {
        double d;
        std::memcpy(&d, &bits, sizeof d);
        return d;
      }
    }
    return 0.0;
  }
  void skip(PlyType t, u64 n) {
    const u64 bytes = saturating_mul(n, ply_size(t));
    need(bytes);
    p_ += bytes;
  }
  /// Skips `n` fixed-size entries of `row` bytes each in one step.
  void skip_rows(u64 n, u64 row) { skip(PlyType::UInt8, saturating_mul(n, row)); }
  [[noreturn]] void error(const std::string& what) const {
    fail(path_, "element " + *element + " " + std::to_string(index) + ": " + what);
  }
  [[noreturn]] void fail_here(const std::string& what) const { fail(path_, what); }

private:
  void need(u64 bytes) const {
    if (bytes > static_cast<u64>(end_ - p_)) fail(path_, "file ends inside element " + *element + " " + std::to_string(index));
  }
  const std::string& path_;
  const unsigned char* p_;
  const unsigned char* end_;
  bool big_;
};

/// ASCII body: whitespace-separated numbers, with line numbers for messages.
class PlyAsciiBody {
public:
  PlyAsciiBody(const std::string& path, const char* begin, const char* end, long first_line)
      : path_(path), cur_(begin, end, false), line_offset_(first_line - 1) {}

  const std::string* element = nullptr;
  u64 index = 0;

  double scalar(PlyType) {
    const std::string_view t = cur_.token();
    if (t.empty()) fail(path_, "file ends inside element " + *element + " " + std::to_string(index));
    double v = 0.0;
    if (!parse_double(t, v)) error("invalid number " + excerpt(t));
    return v;
  }
  void skip(PlyType t, u64 n) {
    for (u64 k = 0; k < n; ++k) scalar(t);
  }
  void skip_rows(u64 n, u64 per_row) { skip(PlyType::Float64, saturating_mul(n, per_row)); }
  [[noreturn]] void error(const std::string& what) const {
    fail_here("element " + *element + " " + std::to_string(index) + ": " + what);
  }
  [[noreturn]] void fail_here(const std::string& what) const { fail_line(path_, cur_.line() + line_offset_, what); }

private:
  const std::string& path_;
  TextCursor cur_;
  long line_offset_;
};

template <class Body>
u64 read_list_count(Body& body, PlyType t) {
  const double c = body.scalar(t);
  if (!(c >= 0.0 && c <= 9007199254740992.0) || c != std::floor(c))
    body.error("invalid list length " + number_text(c));
  return static_cast<u64>(c);
}

struct PlyLayout {
  int vertex_element = -1;
  int xyz[3] = {-1, -1, -1};
  int face_element = -1;
  int index_list = -1;
};

template <class Body>
void read_ply_body(Body& body, const std::vector<PlyElement>& elements, const PlyLayout& layout, PolygonSoup& soup) {
  const int nv = layout.vertex_element >= 0 ? static_cast<int>(elements[layout.vertex_element].count) : 0;
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const PlyElement& el = elements[e];
    if (el.props.empty()) continue;  // nothing stored per entry
    body.element = &el.name;
    body.index = 0;
    const bool is_vertex = static_cast<int>(e) == layout.vertex_element;
    const bool is_face = static_cast<int>(e) == layout.face_element;
    if (!is_vertex && !is_face) {
      const bool fixed = std::none_of(el.props.begin(), el.props.end(), [](const PlyProperty& p) { return p.is_list; });
      if (fixed) {
        u64 row = 0;
        for (const PlyProperty& p : el.props) row += std::is_same_v<Body, PlyBinaryBody> ? ply_size(p.type) : 1;
        body.skip_rows(el.count, row);
        continue;
      }
    }
    if (is_vertex) soup.points.reserve(static_cast<std::size_t>(el.count));
    if (is_face) soup.faces.reserve(static_cast<std::size_t>(el.count));
    for (u64 i = 0; i < el.count; ++i) {
      body.index = i;
      double c[3] = {0.0, 0.0, 0.0};
      std::vector<int>* face = is_face ? &soup.faces.emplace_back() : nullptr;
      for (std::size_t k = 0; k < el.props.size(); ++k) {
        const PlyProperty& p = el.props[k];
        const int ik = static_cast<int>(k);
        if (p.is_list) {
          const u64 n = read_list_count(body, p.count_type);
          if (is_face && ik == layout.index_list) {
            if (n < 3) body.error("face has " + std::to_string(n) + " vertices (at least 3 needed)");
            if (n <= 64) face->reserve(static_cast<std::size_t>(n));
            for (u64 j = 0; j < n; ++j) {
              const double v = body.scalar(p.type);
              if (!(v >= 0.0 && v < nv) || v != std::floor(v))
                body.error("face index " + number_text(v) + " out of range (file has " + std::to_string(nv) +
                           " vertices)");
              face->push_back(static_cast<int>(v));
            }
          } else {
            body.skip(p.type, n);
          }
        } else if (is_vertex && (ik == layout.xyz[0] || ik == layout.xyz[1] || ik == layout.xyz[2])) {
          c[ik == layout.xyz[0] ? 0 : ik == layout.xyz[1] ? 1 : 2] = body.scalar(p.type);
        } else {
          body.skip(p.type, 1);
        }
      }
      if (is_vertex) {
        if (!all_finite(c)) body.fail_here(non_finite(static_cast<std::size_t>(i)));
        soup.points.emplace_back(c[0], c[1], c[2]);
      }
    }
  }
}

std::vector<std::string_view> split_blanks(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    const std::size_t b = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    if (i > b) out.push_back(line.substr(b, i - b));
  }
  return out;
}

}  // namespace

void read_ply(const std::string& path, const std::string& data, PolygonSoup& soup) {
  enum class Format { None, Ascii, BinaryLittle, BinaryBig } format = Format::None;
  std::vector<PlyElement> elements;
  std::size_t pos = 0;
  long line = 0;
  bool ended = false;
  while (pos < data.size() && !ended) {
    const std::size_t nl = data.find('\n', pos);
    const std::size_t stop = nl == std::string::npos ? data.size() : nl;
    const std::vector<std::string_view> w = split_blanks(std::string_view(data).substr(pos, stop - pos));
    pos = nl == std::string::npos ? data.size() : nl + 1;
    ++line;
    if (line == 1) {
      if (w.size() != 1 || w[0] != "ply") fail(path, "not a PLY file (first line is not 'ply')");
      continue;
    }
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() < 2) fail_line(path, line, "format line without a format");
      if (w[1] == "ascii") format = Format::Ascii;
      else if (w[1] == "binary_little_endian") format = Format::BinaryLittle;
      else if (w[1] == "binary_big_endian") format = Format::BinaryBig;
      else fail_line(path, line, "unknown PLY format " + excerpt(w[1]));
    } else if (w[0] == "element") {
      PlyElement el;
      if (w.size() != 3) fail_line(path, line, "expected 'element <name> <count>'");
      el.name = std::string(w[1]);
      const auto r = std::from_chars(w[2].data(), w[2].data() + w[2].size(), el.count);
      if (r.ec != std::errc() || r.ptr != w[2].data() + w[2].size())
        fail_line(path, line, "invalid element count " + excerpt(w[2]));
      el.line = line;
      elements.push_back(std::move(el));
    } else if (w[0] == "property") {
      if (elements.empty()) fail_line(path, line, "property before any element");
      PlyProperty p;
      bool ok = false;
      if (w.size() == 5 && w[1] == "list") {
        p.is_list = true;
        ok = ply_type(w[2], p.count_type) && ply_type(w[3], p.type);
        p.name = std::string(w[4]);
      } else if (w.size() == 3) {
        ok = ply_type(w[1], p.type);
        p.name = std::string(w[2]);
      }
      if (!ok) fail_line(path, line, "unsupported property declaration");
      elements.back().props.push_back(std::move(p));
    } else if (w[0] == "end_header") {
      ended = true;
    } else {
      fail_line(path, line, "unexpected header line starting with " + excerpt(w[0]));
    }
  }
  if (!ended) fail(path, "PLY header has no end_header line");
  if (format == Format::None) fail(path, "PLY header has no format line");

  PlyLayout layout;
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const PlyElement& el = elements[e];
    if (el.name == "vertex" && layout.vertex_element < 0) {
      layout.vertex_element = static_cast<int>(e);
      for (std::size_t k = 0; k < el.props.size(); ++k)
        for (int d = 0; d < 3; ++d)
          if (!el.props[k].is_list && el.props[k].name == std::string(1, "xyz"[d]) && layout.xyz[d] < 0)
            layout.xyz[d] = static_cast<int>(k);
      for (int d = 0; d < 3; ++d)
        if (layout.xyz[d] < 0)
          fail_line(path, el.line, std::string("vertex element has no scalar property ") + "xyz"[d]);
    } else if (el.name == "face" && layout.face_element < 0) {
      layout.face_element = static_cast<int>(e);
      for (std::size_t k = 0; k < el.props.size(); ++k)
        if (el.props[k].is_list && (el.props[k].name == "vertex_indices" || el.props[k].name == "vertex_index")) {
          layout.index_list = static_cast<int>(k);
          break;
        }
      if (layout.index_list < 0) fail_line(path, el.line, "face element has no vertex_indices list property");
    }
  }
  if (layout.vertex_element < 0 || layout.face_element < 0 || elements[layout.vertex_element].count == 0 ||
      elements[layout.face_element].count == 0)
    fail(path, "contains no faces");
  for (int e : {layout.vertex_element, layout.face_element})
    if (elements[e].count > static_cast<u64>(INT_MAX))
      fail_line(path, elements[e].line, "too many entries in element " + elements[e].name);

  // Shortest possible body: binary lists hold at least their length; ASCII
  // values take at least one character and one separator each.
  const bool ascii = format == Format::Ascii;
  const u64 body_bytes = data.size() - pos;
  u64 needed = 0;
  for (const PlyElement& el : elements) {
    u64 row = 0;
    for (const PlyProperty& p : el.props) row += ascii ? 2 : ply_size(p.is_list ? p.count_type : p.type);
    needed = saturating_add(needed, saturating_mul(el.count, row));
    if (needed > body_bytes + (ascii ? 1 : 0))
      fail_line(path, el.line,
                "header declares " + std::to_string(el.count) + " entries of element " + el.name +
                    ", more than the " + std::to_string(body_bytes) + " bytes after the header can hold");
  }

  if (ascii) {
    PlyAsciiBody body(path, data.data() + pos, data.data() + data.size(), line + 1);
    read_ply_body(body, elements, layout, soup);
  } else {
    const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
    PlyBinaryBody body(path, bytes + pos, bytes + data.size(), format == Format::BinaryBig);
    read_ply_body(body, elements, layout, soup);
  }
}


}  // namespace embed::detail
