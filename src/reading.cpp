// Reading: dispatch by format, and the repairs common to every format.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <fast_float/fast_float.h>
#include <cerrno>
#include <memory>
#include <optional>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "counted.hpp"
#include "memory_check.hpp"
#include "reading_detail.hpp"
#include "tpdm/parallel.hpp"

namespace tpdm {
namespace detail {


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

double parse_any_number(const TextCursor& cursor, std::string_view token, const char* what) {
  if (token.empty()) cursor.fail(std::string("unexpected end of line: expected ") + what);
  const char* first = token.data();
  const char* last = first + token.size();
  if (*first == '+') ++first;
  double value = 0.0;
  const auto result = fast_float::from_chars(first, last, value);
  if (result.ec != std::errc() && result.ec != std::errc::result_out_of_range)
    cursor.fail("expected " + std::string(what) + ", found '" + std::string(token.substr(0, 40)) + "'");
  if (result.ptr != last) cursor.fail("expected " + std::string(what) + ", found '" + std::string(token.substr(0, 40)) + "'");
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
  if (polygon.size() <= kFanLimit) {
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
      mesh_.triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
    return;
  }
  // Recursive ear cutting: every other ear (r[k], r[k+1], r[k+2]) is cut, the
  // ring of the vertices left is cut again, until a triangle is left. n - 2
  // triangles, a valence of at most about 2 log2(n) per vertex, and triangles
  // of each round twice the size of the last (a fan would give one vertex n - 1
  // edges and slivers across the polygon). Valid for convex polygons, as the fan.
  ring_.assign(polygon.begin(), polygon.end());
  while (ring_.size() > 3) {
    next_.clear();
    std::size_t k = 0;
    for (; k + 2 < ring_.size(); k += 2) {
      mesh_.triangles.push_back({ring_[k], ring_[k + 1], ring_[k + 2]});
      next_.push_back(ring_[k]);
    }
    for (; k < ring_.size(); ++k) next_.push_back(ring_[k]);
    ring_.swap(next_);
  }
  mesh_.triangles.push_back({ring_[0], ring_[1], ring_[2]});
}

void MeshBuilder::add_strip(std::span<const Index> strip) {
  ++polygons_;
  for (std::size_t k = 2; k < strip.size(); ++k) {
    const Index a = strip[k - 2], b = strip[k - 1], c = strip[k];
    if (a == b || b == c || a == c) continue;
    mesh_.triangles.push_back(k % 2 == 0 ? Triangle{a, b, c} : Triangle{b, a, c});
  }
}

Mesh MeshBuilder::finish(ReadReport* report) {
  if (mesh_.points.empty()) throw_input_error(name_, 0, "empty mesh: no vertices");
  if (mesh_.triangles.empty()) throw_input_error(name_, 0, "empty mesh: no faces");
  // Any finite coordinates, as long as their differences are finite too.
  Vec3 lo = mesh_.points[0], hi = lo;
  for (const Vec3& p : mesh_.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (!(hi - lo).allFinite())
    throw_input_error(name_, 0, "coordinates span more than the largest double (differences overflow)");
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
    report->warnings = std::move(extra_warnings_);
    if (dropped > 0)
      report->warnings.push_back(name_ + ": dropped " + counted(dropped, "degenerate triangle", "degenerate triangles") +
                                 " (repeated vertex or zero area)");
    if (unreferenced > 0)
      report->warnings.push_back(name_ + ": ignoring " + counted(unreferenced, "vertex", "vertices") +
                                 " that no face uses");
  }
  return std::move(mesh_);
}

namespace {

bool is_off_header(std::string_view head) {
  if (head.size() < 3 || head.substr(head.size() - 3) != "OFF") return false;
  for (char c : head.substr(0, head.size() - 3))
    if (c != 'C' && c != 'N' && c != 'S' && c != 'T') return false;
  return true;
}

}  // namespace

MeshFormat detect_format(std::string_view bytes, const std::string& name) {
  // Binary STL first: its 80-byte header is free text, its size is exact.
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);  // little endian on the hosts tpdm supports
    if (n > 0 && 84 + 50ull * n <= bytes.size() && bytes.substr(0, 5) != "solid") return MeshFormat::stl;
  }
  const std::string_view text = bytes.substr(bom_size(bytes));
  if (text.substr(0, 4) == "ply\n" || text.substr(0, 4) == "ply\r") return MeshFormat::ply;
  TextCursor in(text.data(), text.data() + std::min<std::size_t>(text.size(), 1 << 16), name);
  const std::string_view head = in.token_any();
  if (is_off_header(head)) return MeshFormat::off;
  std::string lower(head.substr(0, 8));
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower == "solid") return MeshFormat::stl;
  for (const char* k : {"v", "vn", "vt", "f", "o", "g", "s", "mtllib", "usemtl"})
    if (head == k) return MeshFormat::obj;
  throw_input_error(name, 0, "cannot tell the mesh format from the first bytes (give --format off|obj|ply|stl)");
}

}  // namespace detail

std::optional<MeshFormat> format_from_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  std::string ext;
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == "off") return MeshFormat::off;
  if (ext == "obj") return MeshFormat::obj;
  if (ext == "ply") return MeshFormat::ply;
  if (ext == "stl") return MeshFormat::stl;
  return std::nullopt;
}

MeshFormat format_from_path(const std::string& path) {
  if (const auto f = format_from_extension(path)) return *f;
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  std::string ext;
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) ext = path.substr(dot + 1);
  if (ext.empty()) throw_input_error(path, 0, "cannot tell the mesh format from the first bytes (give --format off|obj|ply|stl)");
  throw_input_error(path, 0, "unknown mesh format '" + ext + "' (expected .off, .obj, .ply or .stl, or give --format)");
}

std::optional<MeshFormat> parse_format_name(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower == "off") return MeshFormat::off;
  if (lower == "obj") return MeshFormat::obj;
  if (lower == "ply") return MeshFormat::ply;
  if (lower == "stl") return MeshFormat::stl;
  return std::nullopt;
}

const char* format_name(MeshFormat format) {
  switch (format) {
    case MeshFormat::off: return "off";
    case MeshFormat::obj: return "obj";
    case MeshFormat::ply: return "ply";
    case MeshFormat::stl: return "stl";
  }
  return "?";
}

Mesh parse_mesh(std::string_view bytes, MeshFormat format, const std::string& name, ReadReport* report,
                const ReadOptions& options) {
  // A UTF-8 byte-order mark is skipped in the text formats (STL decides for itself: binary or not).
  const std::string_view text = bytes.substr(detail::bom_size(bytes));
  if (!options.vertex_values.empty() && format != MeshFormat::ply)
    throw_input_error(name, 0, "per-vertex values ('" + options.vertex_values + "') are read from PLY files only");
  switch (format) {
    case MeshFormat::off: return detail::parse_off(text, name, report);
    case MeshFormat::obj: return detail::parse_obj(text, name, report);
    case MeshFormat::ply: return detail::parse_ply(text, name, report, options.vertex_values);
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
    // Read ahead only what fits in memory well: a larger file (or a sparse
    // one whose header announces more than the machine holds) is read as the
    // parser goes, so that its header can be refused at once.
    const bool populate = size <= std::min<std::size_t>(detail::available_memory() / 2, std::size_t{8} << 30);
    void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | (populate ? MAP_POPULATE : 0), fd, 0);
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

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd > 2) ::close(fd);
  }
};

// A pipe, a device or standard input, read through, up to `limit` bytes.
std::string read_stream(int fd, const std::string& name, std::size_t limit) {
  std::string bytes;
  for (;;) {
    const std::size_t at = bytes.size();
    bytes.resize(std::min(at + (std::size_t{1} << 20), limit + 1));
    const ssize_t n = ::read(fd, bytes.data() + at, bytes.size() - at);
    if (n < 0) {
      if (errno == EINTR) {
        bytes.resize(at);
        continue;
      }
      throw_input_error(name, 0, std::string("read error: ") + std::strerror(errno));
    }
    bytes.resize(at + static_cast<std::size_t>(n));
    if (n == 0) break;
    if (bytes.size() > limit)
      throw_input_error(name, 0, "stream larger than the limit of " + std::to_string(limit) +
                                     " bytes (not a regular file; see --stream-limit)");
  }
  return bytes;
}

// The format of `name`: its extension, else the option, else the first bytes.
MeshFormat format_of(const std::string& name, std::string_view bytes, const ReadOptions& options) {
  if (const auto f = format_from_extension(name)) return *f;
  if (options.format) return *options.format;
  try {
    return detail::detect_format(bytes, name);
  } catch (const Error&) {
    format_from_path(name);  // an unknown extension: say so
    throw;
  }
}

}  // namespace

MeshPair read_mesh_pair(const std::string& first, const std::string& second, const ReadOptions& options) {
  MeshPair pair;
  run_both([&] { pair.first = read_mesh(first, &pair.first_report, options); },
           [&] { pair.second = read_mesh(second, &pair.second_report, options); });
  return pair;
}

Mesh read_mesh(const std::string& path, ReadReport* report, const ReadOptions& options) {
  if (path == "-") {
    const std::string name = "standard input";
    const std::string bytes = read_stream(STDIN_FILENO, name, options.stream_limit);
    return parse_mesh(bytes, options.format ? *options.format : detail::detect_format(bytes, name), name, report, options);
  }
  Fd file;
  file.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (file.fd < 0) throw_input_error(path, 0, std::string("cannot open file (") + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(file.fd, &st) != 0) throw_input_error(path, 0, std::string("cannot open file (") + std::strerror(errno) + ")");
  if (S_ISDIR(st.st_mode)) throw_input_error(path, 0, "is a directory, not a mesh file");
  if (S_ISREG(st.st_mode) && st.st_size > 0) {
    const MappedFile map(file.fd, static_cast<std::size_t>(st.st_size));
    if (map.ok()) return parse_mesh(map.bytes(), format_of(path, map.bytes(), options), path, report, options);
  }
  // Pipes, devices, empty files, or no mapping: read through, up to the limit.
  const std::string bytes = read_stream(file.fd, path, options.stream_limit);
  return parse_mesh(bytes, format_of(path, bytes, options), path, report, options);
}

}  // namespace tpdm
