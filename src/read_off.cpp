// OFF: "OFF" (or COFF, NOFF, CNOFF), counts, vertices, faces "n i0 .. in-1".
// Tokens may be spread over lines; '#' starts a comment.
#include <vector>

#include "counted.hpp"
#include "memory_check.hpp"
#include "reading_detail.hpp"

namespace tpdm::detail {

namespace {

std::size_t count_from(TextCursor& in, const char* what, std::size_t limit) {
  const long long value = parse_integer(in, in.token_any(), what);
  if (value < 0) in.fail(std::string("negative ") + what);
  if (static_cast<unsigned long long>(value) > limit) in.fail(std::string(what) + " too large for this file");
  return static_cast<std::size_t>(value);
}

}  // namespace

Mesh parse_off(std::string_view bytes, const std::string& name, ReadReport* report) {
  TextCursor in(bytes.data(), bytes.data() + bytes.size(), name);
  std::string_view head = in.token_any();
  // "OFF", or with the prefixes of colours, normals and texture coordinates
  // (COFF, NOFF, STOFF, ...): what follows the coordinates on a line is ignored.
  if (head.size() >= 3 && head.substr(head.size() - 3) == "OFF") {
    for (char c : head.substr(0, head.size() - 3))
      if (c != 'C' && c != 'N' && c != 'S' && c != 'T') in.fail("not an OFF file: header '" + std::string(head.substr(0, 40)) + "'");
  } else {
    in.fail("not an OFF file: expected 'OFF', found '" + std::string(head.substr(0, 40)) + "'");
  }
  // A vertex takes at least 6 bytes ("0 0 0\n"), a face at least 8.
  const std::size_t nv = count_from(in, "vertex count", bytes.size() / 6 + 1);
  const std::size_t nf = count_from(in, "face count", bytes.size() / 8 + 1);
  (void)count_from(in, "edge count", bytes.size());

  require_memory(nv * sizeof(Vec3) + 2 * nf * sizeof(Triangle), name, "the mesh its header announces");
  MeshBuilder builder(name);
  builder.reserve(nv, nf * 2);
  in.next_line();
  for (std::size_t i = 0; i < nv; ++i) {
    in.skip_space_and_comments();
    if (in.at_end()) in.fail("truncated file: expected " + counted(nv, "vertex", "vertices") + ", found " + std::to_string(i));
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = parse_coordinate(in, in.token_on_line(), "a vertex coordinate");
    builder.add_point(p);
    in.next_line();  // colours, normals or texture coordinates are ignored
  }
  std::vector<Index> polygon;
  for (std::size_t f = 0; f < nf; ++f) {
    in.skip_space_and_comments();
    if (in.at_end()) in.fail("truncated file: expected " + counted(nf, "face", "faces") + ", found " + std::to_string(f));
    const long long n = parse_integer(in, in.token_on_line(), "a face size");
    if (n < 0) in.fail("face with " + std::to_string(n) + " vertices");
    if (n < 3) in.fail("face with " + counted(std::size_t(n), "vertex", "vertices") + " (at least 3 needed)");
    if (static_cast<unsigned long long>(n) > bytes.size()) in.fail("face size too large");
    polygon.clear();
    for (long long k = 0; k < n; ++k) {
      const long long v = parse_integer(in, in.token_on_line(), "a vertex index");
      if (v < 0 || static_cast<unsigned long long>(v) >= nv)
        in.fail("vertex index " + std::to_string(v) + " out of range [0, " + std::to_string(nv) + ")");
      polygon.push_back(static_cast<Index>(v));
    }
    builder.add_polygon(polygon);
    in.next_line();
  }
  return builder.finish(report);
}

}  // namespace tpdm::detail
