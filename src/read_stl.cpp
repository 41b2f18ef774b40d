// STL: binary (80-byte header, count, 50 bytes per facet) or ascii
// ("solid ... facet ... vertex x y z ... endsolid", keywords in any case).
// Binary when the facet count fits the file's size, even if the header starts
// with "solid" (many exporters write it there); bytes after the last facet are
// ignored with a warning. Corners with identical coordinates are welded into
// one vertex, so that the surface is connected.
#include <bit>
#include <cctype>
#include <cstring>
#include <unordered_map>
#include <vector>

#include "counted.hpp"
#include "memory_check.hpp"
#include "reading_detail.hpp"

namespace tpdm::detail {

namespace {

struct PointKey {
  std::uint64_t x, y, z;
  bool operator==(const PointKey&) const = default;
};
struct PointKeyHash {
  std::size_t operator()(const PointKey& k) const noexcept {
    std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
    h ^= k.y + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= k.z + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
};

class Welder {
 public:
  explicit Welder(MeshBuilder& b, std::size_t corners) : b_(b) { map_.reserve(corners / 4 + 16); }
  Index add(const Vec3& p) {
    auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v == 0.0 ? 0.0 : v); };
    const PointKey key{bits(p[0]), bits(p[1]), bits(p[2])};
    const auto [it, inserted] = map_.try_emplace(key, static_cast<Index>(b_.mesh().points.size()));
    if (inserted) b_.add_point(p);
    return it->second;
  }

 private:
  MeshBuilder& b_;
  std::unordered_map<PointKey, Index, PointKeyHash> map_;
};

std::uint32_t read_le32(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | std::uint32_t{b[2]} << 16 | std::uint32_t{b[3]} << 24;
}

float read_le_float(const char* p) { return std::bit_cast<float>(read_le32(p)); }

// The facet count of a binary file fits its size: 84 + 50 n bytes, or more.
// Ascii text cannot pass for one below 7 GB (bytes 80-83 are printable or
// white space, so n >= 0x09090909).
bool fits_binary(std::string_view bytes) {
  if (bytes.size() < 84) return false;
  const std::uint32_t n = read_le32(bytes.data() + 80);
  return 84 + 50ull * n <= bytes.size();
}

bool starts_with_solid(std::string_view bytes) {
  std::size_t i = bom_size(bytes);
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
  if (bytes.size() - i < 5) return false;
  std::string head(bytes.substr(i, 5));
  for (char& c : head) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return head == "solid";
}

Mesh parse_binary(std::string_view bytes, const std::string& name, ReadReport* report) {
  if (bytes.size() < 84) throw_input_error(name, 0, "truncated file: binary STL shorter than its 84-byte header");
  const std::uint32_t n = read_le32(bytes.data() + 80);
  if (84 + 50ull * n > bytes.size())
    throw_input_error(name, 0, "truncated file: binary STL announces " + counted(n, "facet", "facets") + ", file holds " +
                                   std::to_string((bytes.size() - 84) / 50));
  require_memory(std::size_t{n} * (sizeof(Triangle) + 2 * sizeof(Vec3)), name, "the facets its header announces");
  MeshBuilder builder(name);
  builder.reserve(n / 2 + 3, n);
  if (const std::size_t extra = bytes.size() - 84 - 50ull * n; extra > 0)
    builder.warn(name + ": ignoring " + counted(extra, "byte", "bytes") + " after the last of the " +
                 counted(n, "facet", "facets"));
  Welder welder(builder, 3ull * n);
  const char* p = bytes.data() + 84;
  for (std::uint32_t f = 0; f < n; ++f, p += 50) {
    Index tri[3];
    for (int k = 0; k < 3; ++k) {
      const char* c = p + 12 + 12 * k;
      const Vec3 q(read_le_float(c), read_le_float(c + 4), read_le_float(c + 8));
      if (!q.allFinite()) throw_input_error(name, 0, "facet " + std::to_string(f) + ": non-finite value (expected a vertex coordinate)");
      tri[k] = welder.add(q);
    }
    builder.add_polygon(tri);
  }
  return builder.finish(report);
}

Mesh parse_ascii(std::string_view bytes, const std::string& name, ReadReport* report) {
  TextCursor in(bytes.data(), bytes.data() + bytes.size(), name);
  MeshBuilder builder(name);
  Welder welder(builder, bytes.size() / 40);
  std::vector<Index> polygon;
  bool in_facet = false;
  bool ended = false;
  std::string key;
  while (!in.at_end()) {
    const std::string_view token = in.token_on_line();
    key.assign(token.substr(0, 16));
    for (char& c : key) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (key == "facet") {
      if (in_facet) in.fail("'facet' inside another facet");
      in_facet = true;
      polygon.clear();
    } else if (key == "vertex") {
      if (!in_facet) in.fail("'vertex' outside a facet");
      Vec3 p;
      for (int k = 0; k < 3; ++k) p[k] = parse_coordinate(in, in.token_on_line(), "a vertex coordinate");
      polygon.push_back(welder.add(p));
    } else if (key == "endfacet") {
      if (!in_facet) in.fail("'endfacet' without 'facet'");
      if (polygon.size() < 3) in.fail("facet with " + counted(polygon.size(), "vertex", "vertices") + " (at least 3 needed)");
      builder.add_polygon(polygon);
      in_facet = false;
    } else if (key == "endsolid") {
      ended = true;
    } else if (!key.empty() && key != "solid" && key != "outer" && key != "endloop") {
      in.fail("unexpected token '" + std::string(token.substr(0, 40)) + "' in ascii STL");
    }
    in.next_line();
  }
  if (in_facet || !ended) in.fail("truncated file: ascii STL ends without 'endsolid'");
  return builder.finish(report);
}

}  // namespace

Mesh parse_stl(std::string_view bytes, const std::string& name, ReadReport* report) {
  if (fits_binary(bytes) || !starts_with_solid(bytes)) return parse_binary(bytes, name, report);
  return parse_ascii(bytes.substr(bom_size(bytes)), name, report);
}

}  // namespace tpdm::detail
