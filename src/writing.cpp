// Writing meshes: OFF, OBJ, PLY (binary little endian or ascii), STL (binary or ascii).
// Text formats print the shortest decimal that reads back to the same double.
#include <bit>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <memory>

#include "tpdm/error.hpp"
#include "tpdm/io.hpp"
#include "tpdm/output.hpp"
#include "writing_detail.hpp"

namespace tpdm {
namespace detail {

namespace {

void put_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}
void put_number(std::string& out, std::uint64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}
template <class T>
void put_binary(std::string& out, T v) {
  static_assert(std::endian::native == std::endian::little, "binary writers assume a little-endian host");
  char buf[sizeof(T)];
  std::memcpy(buf, &v, sizeof(T));
  out.append(buf, sizeof(T));
}
void put_point(std::string& out, const Vec3& p) {
  for (int k = 0; k < 3; ++k) {
    if (k) out += ' ';
    put_number(out, p[k]);
  }
}

std::string encode_off(const Mesh& m) {
  std::string out = "OFF\n";
  put_number(out, std::uint64_t{m.points.size()});
  out += ' ';
  put_number(out, std::uint64_t{m.triangles.size()});
  out += " 0\n";
  for (const Vec3& p : m.points) {
    put_point(out, p);
    out += '\n';
  }
  for (const Triangle& t : m.triangles) {
    out += '3';
    for (Index v : t) {
      out += ' ';
      put_number(out, std::uint64_t{v});
    }
    out += '\n';
  }
  return out;
}

std::string encode_obj(const Mesh& m) {
  std::string out;
  for (const Vec3& p : m.points) {
    out += "v ";
    put_point(out, p);
    out += '\n';
  }
  for (const Triangle& t : m.triangles) {
    out += 'f';
    for (Index v : t) {
      out += ' ';
      put_number(out, std::uint64_t{v} + 1);
    }
    out += '\n';
  }
  return out;
}

Vec3 facet_normal(const Mesh& m, const Triangle& t) {
  const Vec3 n = (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]);
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

std::string encode_stl(const Mesh& m, bool binary) {
  std::string out;
  if (binary) {
    out.assign(80, '\0');
    std::memcpy(out.data(), "binary STL written by tpdm", 26);
    put_binary(out, static_cast<std::uint32_t>(m.triangles.size()));
    for (const Triangle& t : m.triangles) {
      const Vec3 n = facet_normal(m, t);
      for (int k = 0; k < 3; ++k) put_binary(out, static_cast<float>(n[k]));
      for (Index v : t)
        for (int k = 0; k < 3; ++k) put_binary(out, static_cast<float>(m.points[v][k]));
      put_binary(out, std::uint16_t{0});
    }
    return out;
  }
  out = "solid tpdm\n";
  for (const Triangle& t : m.triangles) {
    out += "facet normal ";
    put_point(out, facet_normal(m, t));
    out += "\nouter loop\n";
    for (Index v : t) {
      out += "vertex ";
      put_point(out, m.points[v]);
      out += '\n';
    }
    out += "endloop\nendfacet\n";
  }
  out += "endsolid tpdm\n";
  return out;
}

}  // namespace

std::string encode_ply(const Mesh& m, bool binary, const PlyVertexExtras& extras) {
  std::string out = "ply\nformat ";
  out += binary ? "binary_little_endian 1.0\n" : "ascii 1.0\n";
  out += "comment written by tpdm\nelement vertex " + std::to_string(m.points.size()) + "\n";
  const char* coord = extras.float_coordinates ? "float" : "double";
  out += std::string("property ") + coord + " x\nproperty " + coord + " y\nproperty " + coord + " z\n";
  if (extras.quality) out += "property float quality\n";
  if (extras.colours) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out += "element face " + std::to_string(m.triangles.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    if (binary) {
      for (int k = 0; k < 3; ++k) {
        if (extras.float_coordinates) put_binary(out, static_cast<float>(m.points[v][k]));
        else put_binary(out, m.points[v][k]);
      }
      if (extras.quality) put_binary(out, (*extras.quality)[v]);
      if (extras.colours)
        for (std::uint8_t c : (*extras.colours)[v]) put_binary(out, c);
    } else {
      put_point(out, m.points[v]);
      if (extras.quality) {
        out += ' ';
        put_number(out, static_cast<double>((*extras.quality)[v]));
      }
      if (extras.colours)
        for (std::uint8_t c : (*extras.colours)[v]) {
          out += ' ';
          put_number(out, std::uint64_t{c});
        }
      out += '\n';
    }
  }
  for (const Triangle& t : m.triangles) {
    if (binary) {
      put_binary(out, std::uint8_t{3});
      for (Index v : t) put_binary(out, static_cast<std::int32_t>(v));
    } else {
      out += '3';
      for (Index v : t) {
        out += ' ';
        put_number(out, std::uint64_t{v});
      }
      out += '\n';
    }
  }
  return out;
}

}  // namespace detail

void write_mesh(const Mesh& mesh, const std::string& path, const WriteOptions& options) {
  MeshFormat format;
  if (options.format) {
    format = *options.format;
  } else if (const auto f = format_from_extension(path)) {
    format = *f;
  } else {
    throw Error(ErrorCode::output, (path == "-" ? std::string("standard output") : path) +
                                       ": unknown mesh format (expected .off, .obj, .ply or .stl, or give the format)");
  }
  std::string bytes;
  switch (format) {
    case MeshFormat::off: bytes = detail::encode_off(mesh); break;
    case MeshFormat::obj: bytes = detail::encode_obj(mesh); break;
    case MeshFormat::ply: bytes = detail::encode_ply(mesh, options.binary); break;
    case MeshFormat::stl: bytes = detail::encode_stl(mesh, options.binary); break;
  }
  write_file_atomic(path, bytes);
}

}  // namespace tpdm
