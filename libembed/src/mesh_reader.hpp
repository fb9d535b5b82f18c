#pragma once
// Shared parts of the mesh readers (private to libembed): errors with file
// and line, locale-independent number parsing, a bounds-checked text cursor.
//
// The whole file is held in memory and every reader checks each access against
// the end of that buffer, so truncated or hostile files end in an InputError,
// never in an out-of-bounds read. Counts declared in headers (OFF, PLY, binary
// STL) are compared with the bytes actually present before anything is
// reserved: a header cannot make us allocate more than the file could hold.
#include "embed/errors.hpp"
#include "embed/polygon_soup.hpp"
#include "text.hpp"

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
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <unordered_map>
#include <vector>

namespace embed::detail {

using detail::excerpt;
using u64 = std::uint64_t;

[[noreturn]] inline void fail(const std::string& path, const std::string& what) {
  throw InputError(path + ": " + what);
}

[[noreturn]] inline void fail_line(const std::string& path, long line, const std::string& what) {
  throw InputError(path + ": line " + std::to_string(line) + ": " + what);
}

/// A token for an error message: quoted, shortened, non-printables replaced.
inline bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

inline bool all_finite(const double* c) { return std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]); }

inline std::string non_finite(std::size_t vertex) {
  return "vertex " + std::to_string(vertex) + " has a non-finite coordinate";
}

/// A value read from a file, written as an integer when it is one.
inline std::string number_text(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e18) return std::to_string(static_cast<long long>(v));
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

inline u64 saturating_mul(u64 a, u64 b) {
  if (a != 0 && b > std::numeric_limits<u64>::max() / a) return std::numeric_limits<u64>::max();
  return a * b;
}

inline u64 saturating_add(u64 a, u64 b) {
  return (b > std::numeric_limits<u64>::max() - a) ? std::numeric_limits<u64>::max() : a + b;
}

// ---------------------------------------------------------------------------
// Numbers. std::from_chars is locale-independent and allocation-free.

/// Skips one leading '+' (from_chars does not accept it); false if what is
/// left is empty or starts with a second sign.
inline bool skip_plus(const char*& b, const char* e) {
  if (b != e && *b == '+') {
    ++b;
    if (b != e && *b == '-') return false;
  }
  return b != e;
}

inline bool parse_double(std::string_view t, double& out) {
  const char* b = t.data();
  const char* e = b + t.size();
  if (!skip_plus(b, e)) return false;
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

inline bool parse_int(std::string_view t, long long& out) {
  const char* b = t.data();
  const char* e = b + t.size();
  if (!skip_plus(b, e)) return false;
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


void read_obj(const std::string& path, const std::string& data, PolygonSoup& soup);
void read_off(const std::string& path, const std::string& data, PolygonSoup& soup);
void read_ply(const std::string& path, const std::string& data, PolygonSoup& soup);
void read_stl(const std::string& path, const std::string& data, PolygonSoup& soup);

}  // namespace embed::detail
