// Reading and writing meshes: OFF, OBJ, PLY (ascii, binary little and big
// endian) and STL (ascii and binary). Polygons are fan-triangulated.
#pragma once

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
};

// The format is chosen by the file extension (case-insensitive). Throws
// tpdm::Error (bad_input) with "FILE[:LINE]: message" on any problem: missing
// file, unknown format, truncated data, bad token, NaN/inf coordinate, face
// index out of range, face with fewer than 3 vertices, empty mesh.
Mesh read_mesh(const std::string& path, ReadReport* report = nullptr);

// Two files read at once, one thread each (a comparison's reference and
// distorted mesh; in turn with one thread, run_both). Errors come as if they
// were read in turn: the first file's, when both fail.
struct MeshPair {
  Mesh first, second;
  ReadReport first_report, second_report;
};
MeshPair read_mesh_pair(const std::string& first, const std::string& second);

// Parses a file already in memory; `name` is used in messages.
Mesh parse_mesh(std::string_view bytes, MeshFormat format, const std::string& name,
                ReadReport* report = nullptr);

// Format from the extension of `path`; throws bad_input when unknown.
MeshFormat format_from_path(const std::string& path);

struct WriteOptions {
  bool binary = true;  // PLY and STL: binary (little endian) or ascii
};

// Writes by the extension of `path`; throws tpdm::Error (output) on failure.
void write_mesh(const Mesh& mesh, const std::string& path, const WriteOptions& options = {});

}  // namespace tpdm
