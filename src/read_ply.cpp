// PLY: ascii, binary_little_endian and binary_big_endian. Reads x, y, z of
// "vertex", the index list ("vertex_indices" or "vertex_index") of "face"
// and of "tristrips" (strips with -1 restarts); every other element and
// property is parsed and skipped, and checked for its type only (a NaN in a
// normal or a colour is not an error: the metric does not read it).
#include <bit>
#include <cmath>
#include <cstring>
#include <vector>

#include "counted.hpp"
#include "memory_check.hpp"
#include "reading_detail.hpp"

namespace tpdm::detail {

namespace {

enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;
  bool is_list = false;
  PlyType count_type = PlyType::uint8;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::size_t line = 0;
  std::vector<PlyProperty> properties;
};

bool type_from_name(std::string_view s, PlyType* type) {
  static const struct { const char* a; const char* b; PlyType t; } table[] = {
      {"char", "int8", PlyType::int8},       {"uchar", "uint8", PlyType::uint8},
      {"short", "int16", PlyType::int16},    {"ushort", "uint16", PlyType::uint16},
      {"int", "int32", PlyType::int32},      {"uint", "uint32", PlyType::uint32},
      {"float", "float32", PlyType::float32}, {"double", "float64", PlyType::float64}};
  for (const auto& e : table)
    if (s == e.a || s == e.b) {
      *type = e.t;
      return true;
    }
  return false;
}

std::size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::int8: case PlyType::uint8: return 1;
    case PlyType::int16: case PlyType::uint16: return 2;
    case PlyType::int32: case PlyType::uint32: case PlyType::float32: return 4;
    case PlyType::float64: return 8;
  }
  return 1;
}

bool is_integer_type(PlyType t) { return t != PlyType::float32 && t != PlyType::float64; }

// Reads binary values with bounds checks and the file's byte order.
class BinaryReader {
 public:
  BinaryReader(const char* p, const char* end, bool big_endian, const std::string& name)
      : p_(p), end_(end), swap_(big_endian != (std::endian::native == std::endian::big)), name_(name) {}

  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

  double read(PlyType t, const char* what) {
    const std::size_t n = type_size(t);
    if (remaining() < n) throw_input_error(name_, 0, std::string("truncated file: data ends inside ") + what);
    unsigned char b[8];
    std::memcpy(b, p_, n);
    p_ += n;
    if (swap_)
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    switch (t) {
      case PlyType::int8: { std::int8_t v; std::memcpy(&v, b, 1); return v; }
      case PlyType::uint8: { std::uint8_t v; std::memcpy(&v, b, 1); return v; }
      case PlyType::int16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::uint16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::int32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::uint32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::float32: { float v; std::memcpy(&v, b, 4); return v; }
      case PlyType::float64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0.0;
  }

 private:
  const char* p_;
  const char* end_;
  bool swap_;
  const std::string& name_;
};

struct Header {
  enum class Format { ascii, little, big } format = Format::ascii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;
  std::size_t body_line = 0;
};

Header parse_header(std::string_view bytes, const std::string& name) {
  Header h;
  if (bytes.compare(0, 3, "ply") != 0) throw_input_error(name, 1, "not a PLY file: missing 'ply' magic");
  if (bytes.find("end_header") == std::string::npos) throw_input_error(name, 0, "truncated PLY header: no 'end_header'");
  // Line by line: 'end_header' ends the header only as a line of its own (not inside a comment).
  TextCursor in(bytes.data(), bytes.data() + bytes.size(), name);
  in.next_line();  // "ply"
  bool have_format = false, ended = false;
  while (!in.at_end()) {
    const std::string_view key = in.token_on_line();
    if (key == "end_header") {
      h.body_line = in.line() + 1;
      in.next_line();
      ended = true;
      break;
    }
    if (key == "format") {
      const std::string_view f = in.token_on_line();
      if (f == "ascii") h.format = Header::Format::ascii;
      else if (f == "binary_little_endian") h.format = Header::Format::little;
      else if (f == "binary_big_endian") h.format = Header::Format::big;
      else in.fail("unknown PLY format '" + std::string(f.substr(0, 40)) + "'");
      have_format = true;
    } else if (key == "element") {
      PlyElement e;
      e.name = std::string(in.token_on_line());
      const long long count = parse_integer(in, in.token_on_line(), "an element count");
      if (count < 0) in.fail("negative element count");
      if (static_cast<unsigned long long>(count) > bytes.size()) in.fail("element count larger than the file");
      e.count = static_cast<std::size_t>(count);
      e.line = in.line();
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) in.fail("property before any element");
      PlyProperty prop;
      std::string_view t = in.token_on_line();
      if (t == "list") {
        prop.is_list = true;
        if (!type_from_name(in.token_on_line(), &prop.count_type)) in.fail("unknown PLY list count type");
        if (!is_integer_type(prop.count_type)) in.fail("PLY list count type must be an integer");
        t = in.token_on_line();
      }
      if (!type_from_name(t, &prop.type)) in.fail("unknown PLY property type '" + std::string(t.substr(0, 40)) + "'");
      prop.name = std::string(in.token_on_line());
      if (prop.name.empty()) in.fail("property without a name");
      h.elements.back().properties.push_back(std::move(prop));
    } else if (!key.empty() && key != "comment" && key != "obj_info") {
      in.fail("unexpected PLY header line '" + std::string(key.substr(0, 40)) + "'");
    }
    in.next_line();
  }
  if (!ended) throw_input_error(name, 0, "truncated PLY header: no 'end_header' line");
  if (!have_format) throw_input_error(name, 0, "PLY header has no 'format' line");
  h.body_offset = static_cast<std::size_t>(in.position() - bytes.data());
  return h;
}

// Where x, y, z and the face and strip lists sit in their elements.
struct Layout {
  int vertex_element = -1, face_element = -1, strip_element = -1;
  int x = -1, y = -1, z = -1, indices = -1, strip_indices = -1;
};

// The index list of a face or strip element; -1 when it has none.
int index_list(const PlyElement& el, const std::string& name) {
  int found = -1;
  for (std::size_t k = 0; k < el.properties.size(); ++k) {
    const PlyProperty& p = el.properties[k];
    if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) found = static_cast<int>(k);
  }
  if (found >= 0 && !is_integer_type(el.properties[static_cast<std::size_t>(found)].type))
    throw_input_error(name, el.line, "PLY " + el.name + " indices must be integers");
  return found;
}

Layout find_layout(const Header& h, const std::string& name) {
  Layout l;
  for (std::size_t e = 0; e < h.elements.size(); ++e) {
    const PlyElement& el = h.elements[e];
    if (el.name == "vertex" && l.vertex_element < 0) {
      l.vertex_element = static_cast<int>(e);
      for (std::size_t k = 0; k < el.properties.size(); ++k) {
        const PlyProperty& p = el.properties[k];
        if (p.is_list) continue;
        if (p.name == "x") l.x = static_cast<int>(k);
        if (p.name == "y") l.y = static_cast<int>(k);
        if (p.name == "z") l.z = static_cast<int>(k);
      }
      if (l.x < 0 || l.y < 0 || l.z < 0) throw_input_error(name, el.line, "PLY vertex element lacks x, y or z");
    } else if (el.name == "face" && l.face_element < 0) {
      l.face_element = static_cast<int>(e);
      l.indices = index_list(el, name);
      if (l.indices < 0) throw_input_error(name, el.line, "PLY face element lacks a 'vertex_indices' list");
    } else if (el.name == "tristrips" && l.strip_element < 0) {
      l.strip_element = static_cast<int>(e);
      l.strip_indices = index_list(el, name);
      if (l.strip_indices < 0) throw_input_error(name, el.line, "PLY tristrips element lacks a 'vertex_indices' list");
    }
  }
  if (l.vertex_element < 0) throw_input_error(name, 0, "empty mesh: PLY file has no vertex element");
  if (l.face_element < 0 && l.strip_element < 0)
    throw_input_error(name, 0, "empty mesh: PLY file has no face element (nor tristrips)");
  return l;
}

// Gives the body's values one by one, whatever the encoding.
class ValueSource {
 public:
  ValueSource(std::string_view bytes, const Header& h, const std::string& name)
      : ascii_(h.format == Header::Format::ascii),
        text_(bytes.data() + h.body_offset, bytes.data() + bytes.size(), name, h.body_line),
        binary_(bytes.data() + h.body_offset, bytes.data() + bytes.size(), h.format == Header::Format::big, name) {}
  // `finite`: NaN and infinities are errors (coordinates); other values are taken as they are.
  double next(PlyType t, const char* what, bool finite) {
    if (!ascii_) {
      const double v = binary_.read(t, what);
      if (finite && !std::isfinite(v)) throw_input_error(text_.name(), 0, std::string("non-finite value (expected ") + what + ")");
      return v;
    }
    const std::string_view tok = text_.token_any();
    if (tok.empty()) fail(std::string("truncated file: data ends before ") + what);
    if (is_integer_type(t)) return static_cast<double>(parse_integer(text_, tok, what));
    return finite ? parse_coordinate(text_, tok, what) : parse_any_number(text_, tok, what);
  }
  [[noreturn]] void fail(const std::string& message) const {
    throw_input_error(text_.name(), ascii_ ? text_.line() : 0, message);
  }

 private:
  bool ascii_;
  TextCursor text_;
  BinaryReader binary_;
};

// The common binary layout, read straight from the bytes: the file's byte
// order is the machine's, a vertex element of fixed-size records (x, y, z
// float or double) then a face element whose only property is its index list
// of 32-bit integers, every face a triangle. Anything else, or anything
// wrong (a bad index, a non-finite value, a short file), returns false with
// the builder untouched, and the general reader takes over and reports it.
bool read_plain_binary(std::string_view bytes, const Header& h, const Layout& l, MeshBuilder& builder) {
  if (h.format == Header::Format::ascii || (h.format == Header::Format::big) != (std::endian::native == std::endian::big))
    return false;
  if (h.elements.size() != 2 || l.vertex_element != 0 || l.face_element != 1 || l.strip_element >= 0) return false;
  const PlyElement& ve = h.elements[0];
  const PlyElement& fe = h.elements[1];
  // x, y, z are kept and checked (as the general reader does); the other properties are skipped.
  std::size_t record = 0, offset[3] = {0, 0, 0};
  bool wide[3] = {true, true, true};
  const int axis[3] = {l.x, l.y, l.z};
  for (std::size_t k = 0; k < ve.properties.size(); ++k) {
    const PlyProperty& p = ve.properties[k];
    if (p.is_list) return false;
    const bool is_float = p.type == PlyType::float32 || p.type == PlyType::float64;
    for (int a = 0; a < 3; ++a)
      if (static_cast<int>(k) == axis[a]) {
        if (!is_float) return false;
        offset[a] = record;
        wide[a] = p.type == PlyType::float64;
      }
    record += type_size(p.type);
  }
  if (fe.properties.size() != 1) return false;
  const PlyProperty& list = fe.properties[0];
  if (list.type != PlyType::int32 && list.type != PlyType::uint32) return false;
  const std::size_t count_size = type_size(list.count_type);
  if (!is_integer_type(list.count_type) || count_size > 4) return false;
  const std::size_t nv = ve.count, nf = fe.count;
  const char* p = bytes.data() + h.body_offset;
  const char* const end = bytes.data() + bytes.size();
  if (static_cast<std::size_t>(end - p) / (record ? record : 1) < nv) return false;
  if (static_cast<std::size_t>(end - p) - nv * record < nf * (count_size + 12)) return false;
  Mesh& m = builder.mesh();
  auto give_up = [&m] {
    m.points.clear();
    m.triangles.clear();
    return false;
  };
  auto value = [](const char* at, bool is_double) {
    if (is_double) {
      double x;
      std::memcpy(&x, at, 8);
      return x;
    }
    float f;
    std::memcpy(&f, at, 4);
    return static_cast<double>(f);
  };
  m.points.resize(nv);
  for (std::size_t v = 0; v < nv; ++v, p += record) {
    for (int a = 0; a < 3; ++a) m.points[v][a] = value(p + offset[a], wide[a]);
    if (!m.points[v].allFinite()) return give_up();
  }
  m.triangles.resize(nf);
  for (std::size_t f = 0; f < nf; ++f, p += count_size + 12) {
    std::uint32_t n = 0;
    std::memcpy(&n, p, count_size);  // little-endian: the low bytes
    if (n != 3) return give_up();
    std::uint32_t idx[3];
    std::memcpy(idx, p + count_size, 12);
    for (std::uint32_t i : idx)
      if (i >= nv) return give_up();  // negative int32 too
    m.triangles[f] = {idx[0], idx[1], idx[2]};
  }
  builder.count_polygons(nf);
  return true;
}

}  // namespace

Mesh parse_ply(std::string_view bytes, const std::string& name, ReadReport* report, const std::string& values) {
  const Header h = parse_header(bytes, name);
  const Layout l = find_layout(h, name);
  // The vertex property asked for (a map's "quality"), read by the general reader.
  int value_property = -1;
  if (!values.empty()) {
    const PlyElement& ve = h.elements[static_cast<std::size_t>(l.vertex_element)];
    for (std::size_t k = 0; k < ve.properties.size(); ++k)
      if (!ve.properties[k].is_list && ve.properties[k].name == values) value_property = static_cast<int>(k);
    if (value_property < 0) throw_input_error(name, ve.line, "the PLY vertex element has no property '" + values + "'");
  }
  std::vector<double> vertex_values;
  if (h.format != Header::Format::ascii) {
    // Fixed-size parts alone must fit in the file: refuse absurd counts before allocating.
    std::size_t minimum = 0;
    for (const PlyElement& el : h.elements) {
      std::size_t record = 0;
      for (const PlyProperty& p : el.properties) record += p.is_list ? type_size(p.count_type) : type_size(p.type);
      if (record > 0 && el.count > (bytes.size() - h.body_offset) / record + 1)
        throw_input_error(name, 0, "truncated file: element '" + el.name + "' needs more bytes than the file has");
      minimum += record * el.count;
    }
    if (minimum > bytes.size() - h.body_offset) throw_input_error(name, 0, "truncated file: body shorter than the header says");
  }
  const std::size_t nv = h.elements[static_cast<std::size_t>(l.vertex_element)].count;
  const std::size_t nf = l.face_element >= 0 ? h.elements[static_cast<std::size_t>(l.face_element)].count : 0;
  require_memory(nv * sizeof(Vec3) + 2 * nf * sizeof(Triangle), name, "the mesh its header announces");
  MeshBuilder builder(name);
  if (value_property < 0 && read_plain_binary(bytes, h, l, builder)) return builder.finish(report);
  builder.reserve(nv, nf * 2);
  ValueSource src(bytes, h, name);
  std::vector<Index> polygon;
  for (std::size_t e = 0; e < h.elements.size(); ++e) {
    const PlyElement& el = h.elements[e];
    const bool is_vertex = static_cast<int>(e) == l.vertex_element;
    const bool is_face = static_cast<int>(e) == l.face_element;
    const bool is_strip = static_cast<int>(e) == l.strip_element;
    for (std::size_t i = 0; i < el.count; ++i) {
      Vec3 p = Vec3::Zero();
      for (std::size_t k = 0; k < el.properties.size(); ++k) {
        const PlyProperty& prop = el.properties[k];
        const int ki = static_cast<int>(k);
        if (!prop.is_list) {
          const bool coordinate = is_vertex && (ki == l.x || ki == l.y || ki == l.z);
          const double v = src.next(prop.type, coordinate ? "a vertex coordinate" : "a property value", coordinate);
          if (coordinate) p[ki == l.x ? 0 : ki == l.y ? 1 : 2] = v;
          if (is_vertex && ki == value_property) vertex_values.push_back(v);
          continue;
        }
        const double count = src.next(prop.count_type, "a list count", true);
        const bool indices = is_face && ki == l.indices;
        const bool strip = is_strip && ki == l.strip_indices;
        if (count < 0 || count > static_cast<double>(bytes.size())) src.fail("bad list count " + std::to_string(count));
        if (indices && count < 3)
          src.fail("face with " + counted(static_cast<std::size_t>(count), "vertex", "vertices") + " (at least 3 needed)");
        if (indices || strip) polygon.clear();
        for (std::size_t j = 0; j < static_cast<std::size_t>(count); ++j) {
          const double v = src.next(prop.type, indices || strip ? "a vertex index" : "a list value", indices || strip);
          if (strip && (v == -1 || (prop.type == PlyType::uint32 && v == 4294967295.0))) {  // restart
            builder.add_strip(polygon);
            polygon.clear();
            continue;
          }
          if (indices || strip) {
            if (v < 0 || v >= static_cast<double>(nv))
              src.fail(std::string(indices ? "face " : "strip ") + std::to_string(i) + ": vertex index " +
                       std::to_string(static_cast<long long>(v)) + " out of range [0, " + std::to_string(nv) + ")");
            polygon.push_back(static_cast<Index>(v));
          }
        }
        if (indices) builder.add_polygon(polygon);
        if (strip) builder.add_strip(polygon);
      }
      if (is_vertex) builder.add_point(p);
    }
  }
  Mesh mesh = builder.finish(report);
  if (report) report->vertex_values = std::move(vertex_values);
  return mesh;
}

}  // namespace tpdm::detail
