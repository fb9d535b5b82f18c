// Readers for OBJ, OFF, PLY and STL polygon soups.
//
// The whole file is held in memory and every reader checks each access against
// the end of that buffer, so truncated or hostile files end in an InputError,
// never in an out-of-bounds read. Counts declared in headers (OFF, PLY, binary
// STL) are compared with the bytes actually present before anything is
// reserved: a header cannot make us allocate more than the file could hold.
#include "embed/polygon_soup.hpp"

#include "text.hpp"

#include "embed/errors.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <unordered_map>

namespace embed {
namespace {

namespace fs = std::filesystem;
using detail::excerpt;
using u64 = std::uint64_t;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InputError(path + ": " + what);
}

[[noreturn]] void fail_line(const std::string& path, long line, const std::string& what) {
  throw InputError(path + ": line " + std::to_string(line) + ": " + what);
}

/// A token for an error message: quoted, shortened, non-printables replaced.
bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

bool all_finite(const double* c) { return std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]); }

std::string non_finite(std::size_t vertex) {
  return "vertex " + std::to_string(vertex) + " has a non-finite coordinate";
}

/// A value read from a file, written as an integer when it is one.
std::string number_text(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e18) return std::to_string(static_cast<long long>(v));
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

u64 saturating_mul(u64 a, u64 b) {
  if (a != 0 && b > std::numeric_limits<u64>::max() / a) return std::numeric_limits<u64>::max();
  return a * b;
}

u64 saturating_add(u64 a, u64 b) {
  return (b > std::numeric_limits<u64>::max() - a) ? std::numeric_limits<u64>::max() : a + b;
}

// ---------------------------------------------------------------------------
// Numbers. std::from_chars is locale-independent and allocation-free.

bool parse_double(std::string_view t, double& out) {
  const char* b = t.data();
  const char* e = b + t.size();
  if (b != e && *b == '+') {
    ++b;
    if (b != e && *b == '-') return false;
  }
  if (b == e) return false;
  const auto r = std::from_chars(b, e, out);
  if (r.ec == std::errc::result_out_of_range && r.ptr == e) {
    // Overflow or underflow: strtod gives +-HUGE_VAL (later refused as
    // non-finite) or the tiny value.
    const std::string s(b, e);
    char* stop = nullptr;
    out = std::strtod(s.c_str(), &stop);
    return stop == s.c_str() + s.size();
  }
  return r.ec == std::errc() && r.ptr == e;
}

bool parse_int(std::string_view t, long long& out) {
  const char* b = t.data();
  const char* e = b + t.size();
  if (b != e && *b == '+') {
    ++b;
    if (b != e && *b == '-') return false;
  }
  if (b == e) return false;
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

// ---------------------------------------------------------------------------
// Text scanning with line numbers.

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

class TextCursor {
public:
  TextCursor(const char* begin, const char* end, bool hash_comments)
      : p_(begin), end_(end), comments_(hash_comments) {}

  long line() const { return line_; }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

  /// True when only blanks, newlines and comments are left.
  bool at_end() {
    skip_space();
    return p_ == end_;
  }
  /// True when the current line holds no further token.
  bool at_line_end() {
    while (p_ != end_ && is_blank(*p_)) ++p_;
    return p_ == end_ || *p_ == '\n' || (comments_ && *p_ == '#');
  }
  /// Next token on the current line; empty at the end of the line.
  std::string_view token_on_line() { return at_line_end() ? std::string_view() : take(); }
  /// Next token anywhere; empty at the end of the input.
  std::string_view token() {
    skip_space();
    return p_ == end_ ? std::string_view() : take();
  }
  /// Moves to the '\n' ending the current line (or to the end).
  void skip_to_eol() {
    const void* nl = std::memchr(p_, '\n', remaining());
    p_ = nl ? static_cast<const char*>(nl) : end_;
  }
  /// Moves past the end of the current line.
  void next_line() {
    skip_to_eol();
    if (p_ != end_) {
      ++p_;
      ++line_;
    }
  }

private:
  void skip_space() {
    for (;;) {
      while (p_ != end_ && is_blank(*p_)) ++p_;
      if (p_ == end_) return;
      if (*p_ == '\n') {
        ++p_;
        ++line_;
      } else if (comments_ && *p_ == '#') {
        skip_to_eol();
      } else {
        return;
      }
    }
  }
  std::string_view take() {
    const char* b = p_;
    while (p_ != end_ && !is_blank(*p_) && *p_ != '\n' && !(comments_ && *p_ == '#')) ++p_;
    return {b, static_cast<std::size_t>(p_ - b)};
  }

  const char* p_;
  const char* end_;
  bool comments_;
  long line_ = 1;
};

// ---------------------------------------------------------------------------
// OBJ

void read_obj(const std::string& path, const std::string& data, PolygonSoup& soup) {
  TextCursor cur(data.data(), data.data() + data.size(), true);
  // Faces whose positive indices point past the vertices read so far; checked
  // once the whole file is read, since OBJ readers commonly allow this.
  struct Forward {
    std::size_t face;
    long line;
  };
  std::vector<Forward> forward;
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
    } else if (keyword == "f") {
      const long long defined = static_cast<long long>(soup.points.size());
      std::vector<int>& face = soup.faces.emplace_back();
      bool refers_forward = false;
      for (std::string_view t = cur.token_on_line(); !t.empty(); t = cur.token_on_line()) {
        const std::string_view number = t.substr(0, t.find('/'));
        long long i = 0;
        if (!parse_int(number, i)) fail_line(path, line, "invalid face index " + excerpt(t));
        if (i > 0) {
          if (i > INT_MAX) fail_line(path, line, "face index " + std::to_string(i) + " out of range");
          refers_forward |= i > defined;
          face.push_back(static_cast<int>(i - 1));
        } else if (i < 0) {
          if (-i > defined)
            fail_line(path, line,
                      "face index " + std::to_string(i) + " out of range (" + std::to_string(defined) +
                          " vertices defined before this line)");
          face.push_back(static_cast<int>(defined + i));
        } else {
          fail_line(path, line, "face index 0 is invalid (OBJ indices start at 1)");
        }
      }
      if (face.size() < 3)
        fail_line(path, line, "face has " + std::to_string(face.size()) + " vertices (at least 3 needed)");
      if (refers_forward) forward.push_back({soup.faces.size() - 1, line});
    }
    // Anything else (vn, vt, o, g, s, usemtl, mtllib, l, ...) is not geometry we need.
    cur.next_line();
  }
  const std::size_t n = soup.points.size();
  for (const Forward& f : forward)
    for (int i : soup.faces[f.face])
      if (static_cast<std::size_t>(i) >= n)
        fail_line(path, f.line,
                  "face index " + std::to_string(i + 1) + " out of range (file has " + std::to_string(n) +
                      " vertices)");
}

// ---------------------------------------------------------------------------
// OFF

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

// ---------------------------------------------------------------------------
// PLY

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

// ---------------------------------------------------------------------------
// STL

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

// ---------------------------------------------------------------------------

std::string read_file(const std::string& path) {
  detail::require_regular_file(path);
  std::error_code ec;
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open file for reading");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) fail(path, "cannot determine file size (" + ec.message() + ")");
  std::string data(static_cast<std::size_t>(size), '\0');
  in.read(data.data(), static_cast<std::streamsize>(size));
  if (in.bad()) fail(path, "read error");
  data.resize(static_cast<std::size_t>(in.gcount()));
  return data;
}

}  // namespace

PolygonSoup read_polygon_soup(const std::string& path) {
  const std::string data = read_file(path);
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  void (*reader)(const std::string&, const std::string&, PolygonSoup&) = nullptr;
  if (ext == ".obj") reader = read_obj;
  else if (ext == ".off") reader = read_off;
  else if (ext == ".ply") reader = read_ply;
  else if (ext == ".stl") reader = read_stl;
  else if (ext.empty()) fail(path, "has no file extension (expected .obj, .off, .ply or .stl)");
  else fail(path, "unsupported file extension " + excerpt(ext) + " (expected .obj, .off, .ply or .stl)");

  if (data.empty()) fail(path, "contains no faces (the file is empty)");
  PolygonSoup soup;
  soup.source = path;
  reader(path, data, soup);
  if (soup.points.empty() || soup.faces.empty()) fail(path, "contains no faces");
  return soup;
}

}  // namespace embed
