// OBJ: "v x y z", "f a b c ..." with a, a/t, a//n or a/t/n references,
// 1-based or negative (relative); a backslash at the end of a line continues
// it. Other statements are ignored.
#include <vector>

#include "counted.hpp"
#include "reading_detail.hpp"

namespace tpdm::detail {

Mesh parse_obj(std::string_view bytes, const std::string& name, ReadReport* report) {
  TextCursor in(bytes.data(), bytes.data() + bytes.size(), name, 1, /*continuations=*/true);
  MeshBuilder builder(name);
  builder.reserve(bytes.size() / 40, bytes.size() / 20);
  std::vector<Index> polygon;
  // Faces may refer only to vertices defined before them; they are checked
  // against the count at that point, as OBJ requires.
  while (!in.at_end()) {
    const std::string_view keyword = in.token_on_line();
    if (keyword == "v") {
      Vec3 p;
      for (int k = 0; k < 3; ++k) p[k] = parse_coordinate(in, in.token_on_line(), "a vertex coordinate");
      builder.add_point(p);
    } else if (keyword == "f") {
      polygon.clear();
      const long long nv = static_cast<long long>(builder.mesh().points.size());
      for (std::string_view tok = in.token_on_line(); !tok.empty(); tok = in.token_on_line()) {
        long long v = parse_integer(in, tok, "a vertex index");
        if (v < 0) v = nv + v + 1;  // relative reference
        if (v < 1 || v > nv)
          in.fail("vertex index " + std::string(tok.substr(0, 40)) + " out of range (" +
                  counted(std::size_t(nv), "vertex", "vertices") + " defined so far)");
        polygon.push_back(static_cast<Index>(v - 1));
      }
      if (polygon.size() < 3) in.fail("face with " + counted(polygon.size(), "vertex", "vertices") + " (at least 3 needed)");
      builder.add_polygon(polygon);
    }
    in.next_line();
  }
  return builder.finish(report);
}

}  // namespace tpdm::detail
