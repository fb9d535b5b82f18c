// Reads a polygon soup, choosing the reader by file extension.
#include "mesh_reader.hpp"

namespace embed {

namespace {

namespace fs = std::filesystem;
using namespace detail;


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
