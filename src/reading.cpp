// Reading: dispatch by format, and the repairs common to every format.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fast_float/fast_float.h>
#include <memory>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "reading_detail.hpp"
#include "tpdm/parallel.hpp"

namespace tpdm {
namespace detail {

constexpr double kMaxCoordinate = 1e150;

double parse_coordinate(const TextCursor& cursor, std::string_view token, const char* what) {
  if (token.empty()) cursor.fail(std::string("unexpected end of line: expected ") + what);
  const char* first = token.data();
  const char* last = first + token.size();
  if (*first == '+') ++first;  // fast_float follows from_chars and rejects a leading '+'
  double value = 0.0;
  const auto result = fast_float::from_chars(first, last, value);
  if (result.ec != std::errc() || result.ptr != last)
    cursor.fail("expected " + std::string(what) + ", found '" + std::string(token.substr(0, 40)) + "'");
  if (!std::isfinite(value))
    cursor.fail("non-finite value '" + std::string(token.substr(0, 40)) + "' (expected " + what + ")");
  return value;
}

long long parse_integer(const TextCursor& cursor, std::string_view token, const char* what) {
  if (token.empty()) cursor.fail(std::string("unexpected end of line: expected ") + what);
  const char* first = token.data();
  const char* last = first + token.size();
  const char* slash = std::find(first, last, '/');
  if (first != last && *first == '+') ++first;
  long long value = 0;
  const auto result = std::from_chars(first, slash, value);
  if (result.ec != std::errc() || result.ptr != slash || first == slash)
    cursor.fail("expected " + std::string(what) + ", found '" + std::string(token.substr(0, 40)) + "'");
  return value;
}

void MeshBuilder::reserve(std::size_t vertices, std::size_t faces) {
  mesh_.points.reserve(vertices);
  mesh_.triangles.reserve(faces);
}

void MeshBuilder::add_polygon(std::span<const Index> polygon) {
  ++polygons_;
  for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
    mesh_.triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
}

Mesh MeshBuilder::finish(ReadReport* report) {
  if (mesh_.points.empty()) throw_input_error(name_, 0, "empty mesh: no vertices");
  if (mesh_.triangles.empty()) throw_input_error(name_, 0, "empty mesh: no faces");
  // Squared lengths of larger coordinates overflow double precision.
  for (std::size_t v = 0; v < mesh_.points.size(); ++v)
    if (mesh_.points[v].cwiseAbs().maxCoeff() > kMaxCoordinate)
      throw_input_error(name_, 0, "vertex " + std::to_string(v) + ": coordinate out of range (larger than 1e150)");
  const std::size_t dropped = drop_degenerate_triangles(mesh_);
  if (mesh_.triangles.empty())
    throw_input_error(name_, 0, "empty mesh: all " + std::to_string(dropped) + " faces are degenerate");

  const auto used = referenced_vertices(mesh_);
  const std::size_t unreferenced = static_cast<std::size_t>(std::count(used.begin(), used.end(), 0));
  if (report) {
    *report = ReadReport{};
    report->polygons = polygons_;
    report->degenerate_dropped = dropped;
    report->unreferenced_vertices = unreferenced;
    if (dropped > 0)
      report->warnings.push_back(name_ + ": dropped " + std::to_string(dropped) +
                                 " degenerate triangles (repeated vertex or zero area)");
    if (unreferenced > 0)
      report->warnings.push_back(name_ + ": ignoring " + std::to_string(unreferenced) +
                                 " vertices that no face uses");
  }
  return std::move(mesh_);
}

}  // namespace detail

MeshFormat format_from_path(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  std::string ext;
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == "off") return MeshFormat::off;
  if (ext == "obj") return MeshFormat::obj;
  if (ext == "ply") return MeshFormat::ply;
  if (ext == "stl") return MeshFormat::stl;
  throw_input_error(path, 0,
                    "unknown mesh format '" + ext + "' (expected .off, .obj, .ply or .stl)");
}

Mesh parse_mesh(std::string_view bytes, MeshFormat format, const std::string& name, ReadReport* report) {
  switch (format) {
    case MeshFormat::off: return detail::parse_off(bytes, name, report);
    case MeshFormat::obj: return detail::parse_obj(bytes, name, report);
    case MeshFormat::ply: return detail::parse_ply(bytes, name, report);
    case MeshFormat::stl: return detail::parse_stl(bytes, name, report);
  }
  throw Error(ErrorCode::internal, "unknown mesh format");
}

namespace {

// A regular file mapped in memory, read ahead in one call (MAP_POPULATE):
// no copy of the bytes and no page fault per page.
class MappedFile {
 public:
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  explicit MappedFile(int fd, std::size_t size) : size_(size) {
    void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    if (p != MAP_FAILED) data_ = static_cast<const char*>(p);
  }
  ~MappedFile() {
    if (data_) ::munmap(const_cast<char*>(data_), size_);
  }
  bool ok() const { return data_ != nullptr; }
  std::string_view bytes() const { return {data_, size_}; }

 private:
  const char* data_ = nullptr;
  std::size_t size_;
};

}  // namespace

MeshPair read_mesh_pair(const std::string& first, const std::string& second) {
  MeshPair pair;
  run_both([&] { pair.first = read_mesh(first, &pair.first_report); },
           [&] { pair.second = read_mesh(second, &pair.second_report); });
  return pair;
}

Mesh read_mesh(const std::string& path, ReadReport* report) {
  const MeshFormat format = format_from_path(path);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw_input_error(path, 0, "cannot open file (missing or unreadable)");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(::fdopen(fd, "rb"), &std::fclose);
  if (!file) {
    ::close(fd);
    throw_input_error(path, 0, "cannot open file (missing or unreadable)");
  }
  struct stat st {};
  const bool have_stat = ::fstat(fd, &st) == 0;
  if (have_stat && S_ISDIR(st.st_mode)) throw_input_error(path, 0, "read error (is it a directory?)");
  if (have_stat && S_ISREG(st.st_mode) && st.st_size > 0) {
    const MappedFile map(fd, static_cast<std::size_t>(st.st_size));
    if (map.ok()) return parse_mesh(map.bytes(), format, path, report);
  }
  // Pipes, empty files, or no mapping: read it whole.
  std::string bytes;
  char buffer[1 << 16];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, file.get())) > 0) bytes.append(buffer, n);
  if (std::ferror(file.get())) throw_input_error(path, 0, "read error (is it a directory?)");
  return parse_mesh(bytes, format, path, report);
}

}  // namespace tpdm
