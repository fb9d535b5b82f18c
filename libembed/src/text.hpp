#pragma once
// Text helpers shared by the readers (private to libembed).
#include "embed/errors.hpp"

#include <algorithm>
#include <filesystem>
#include <string>
#include <string_view>

namespace embed::detail {

/// A token quoted for an error message: at most 40 characters, with
/// non-printable bytes shown as '?' so that binary junk cannot garble a terminal.
inline std::string excerpt(std::string_view token) {
  if (token.empty()) return "end of file";
  const std::size_t shown = std::min<std::size_t>(token.size(), 40);
  std::string s = "'";
  for (std::size_t i = 0; i < shown; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    s += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (token.size() > shown) s += "...";
  return s + "'";
}

/// Refuses paths that are missing, directories, or not regular files
/// (FIFOs and devices could block or never end).
/// @throw InputError naming the path
inline void require_regular_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) throw InputError(path + ": cannot open file (no such file)");
  if (ec) throw InputError(path + ": cannot open file (" + ec.message() + ")");
  if (st.type() == fs::file_type::directory) throw InputError(path + ": is a directory, not a file");
  if (st.type() != fs::file_type::regular) throw InputError(path + ": is not a regular file");
}

}  // namespace embed::detail
