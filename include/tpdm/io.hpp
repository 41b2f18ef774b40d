// Reading and writing meshes: OFF, OBJ, PLY (ascii, binary little and big
// endian) and STL (ascii and binary). Polygons are fan-triangulated.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tpdm/mesh.hpp"

namespace tpdm {

enum class MeshFormat { off, obj, ply, stl };

// What reading found and repaired; the mesh is still usable.
struct ReadReport {
  std::size_t polygons = 0;             // faces in the file (before triangulation)
  std::size_t degenerate_dropped = 0;   // triangles with a repeated index or zero area
  std::size_t unreferenced_vertices = 0;
  std::vector<std::string> warnings;    // one line each, ready to print
  std::vector<double> vertex_values;    // with ReadOptions::vertex_values: one per vertex
};

struct ReadOptions {
  // The format of standard input and of files without a known extension
  // (.off, .obj, .ply, .stl: those are read by it); when empty, the first
  // bytes tell.
  std::optional<MeshFormat> format;
  // Pipes, devices and standard input are read through, and refused past
  // this many bytes (a link to /dev/zero would never end). Regular files
  // are mapped in memory whatever their size.
  std::size_t stream_limit = std::size_t{4} << 30;
  // A PLY vertex property to return in ReadReport::vertex_values (a map's
  // "quality"); "" for none. A file without it is an input error.
  std::string vertex_values;
};

// Reads a mesh file; "-" is standard input. Throws tpdm::Error (bad_input)
// with "FILE[:LINE]: message" on any problem: missing file, unknown format,
// truncated data, bad token, NaN/inf coordinate, face index out of range,
// face with fewer than 3 vertices, empty mesh; (insufficient_memory) when
// the counts of its header need more memory than is available.
// Polygons of up to 8 vertices are fan-triangulated, larger ones by
// recursive ear cutting (no vertex of high valence is made).
Mesh read_mesh(const std::string& path, ReadReport* report = nullptr, const ReadOptions& options = {});

// Two files read at once, one thread each (a comparison's reference and
// distorted mesh; in turn with one thread, run_both). Errors come as if they
// were read in turn: the first file's, when both fail.
struct MeshPair {
  Mesh first, second;
  ReadReport first_report, second_report;
};
MeshPair read_mesh_pair(const std::string& first, const std::string& second, const ReadOptions& options = {});

// Parses a file already in memory; `name` is used in messages (of `options`,
// only vertex_values is used).
Mesh parse_mesh(std::string_view bytes, MeshFormat format, const std::string& name,
                ReadReport* report = nullptr, const ReadOptions& options = {});

// Format from the extension of `path` (case-insensitive); throws bad_input when unknown.
MeshFormat format_from_path(const std::string& path);
std::optional<MeshFormat> format_from_extension(const std::string& path);
// "off", "obj", "ply", "stl" (any case); empty for anything else.
std::optional<MeshFormat> parse_format_name(std::string_view name);
const char* format_name(MeshFormat format);

struct WriteOptions {
  bool binary = true;               // PLY and STL: binary (little endian) or ascii
  std::optional<MeshFormat> format;  // empty: from the extension of the path
};

// Writes the mesh atomically (output.hpp: the old file or nothing is left on
// any failure); "-" is standard output (then `options.format` is needed).
// Throws tpdm::Error (output) on failure.
void write_mesh(const Mesh& mesh, const std::string& path, const WriteOptions& options = {});

}  // namespace tpdm
