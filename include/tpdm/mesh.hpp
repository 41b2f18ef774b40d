// The plain mesh type: vertex positions and triangle indices, nothing else.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

namespace tpdm {

struct Adjacency;  // adjacency.hpp

using Vec3 = Eigen::Vector3d;
using Index = std::uint32_t;
using Triangle = std::array<Index, 3>;

struct Mesh {
  std::vector<Vec3> points;
  std::vector<Triangle> triangles;

  std::size_t vertex_count() const { return points.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
};

struct BoundingBox {
  Vec3 min = Vec3::Constant(0.0);
  Vec3 max = Vec3::Constant(0.0);
  Vec3 center() const { return 0.5 * min + 0.5 * max; }  // no overflow for any finite box
  double diagonal() const {
    const Vec3 d = max - min;
    const double n = d.norm();  // squares: safe within 1e-140 .. 1e150
    return n > 1e-140 && n < 1e150 ? n : d.stableNorm();
  }
};

// Box of the vertices referenced by at least one triangle (unreferenced
// vertices are ignored everywhere in tpdm).
BoundingBox bounding_box(const Mesh& mesh);

enum class BoxKind {
  principal,     // aligned with the principal axes of the vertices: rotation-invariant
  axis_aligned,  // aligned with x, y, z, as the paper's CGAL box
};

// Diagonal of the bounding box of the referenced vertices. The curvature
// radius is a fraction of it (Sec. 3.2); the principal box makes TPDM
// invariant to rigid motions (docs/choices.md).
double box_diagonal(const Mesh& mesh, BoxKind kind = BoxKind::principal);

// referenced[v] != 0 when some triangle uses vertex v.
std::vector<std::uint8_t> referenced_vertices(const Mesh& mesh);

// A triangle with a repeated vertex, or whose area is below 1e-12 times its
// longest edge squared: it has no normal, hence no dihedral angle. Scale-free:
// the same answer for the triangle scaled by any factor that keeps its
// coordinates finite.
bool is_degenerate(const Mesh& mesh, const Triangle& t);

// Removes the degenerate triangles (vertices stay, so indices keep their
// meaning); returns how many were removed.
std::size_t drop_degenerate_triangles(Mesh& mesh);
std::size_t count_degenerate_triangles(const Mesh& mesh);

// Vertices with the same coordinates merged into one (as Metro's -L): the
// mesh with the first of each group kept, in order, and for every input
// vertex the index of the vertex it became.
struct WeldedMesh {
  Mesh mesh;
  std::vector<Index> map;   // input vertex -> welded vertex
  std::size_t merged = 0;   // input vertices merged into another
};
WeldedMesh weld_vertices(const Mesh& mesh);

// (p1 - p0) x (p2 - p0): twice the area times the unit normal.
inline Vec3 area_vector(const Mesh& mesh, const Triangle& t) {
  const Vec3& a = mesh.points[t[0]];
  return (mesh.points[t[1]] - a).cross(mesh.points[t[2]] - a);
}

// Area of each triangle (half the norm of its area vector).
std::vector<double> triangle_areas(const Mesh& mesh);

// Area-weighted vertex normals (unit; zero for unreferenced vertices). With
// the connectivity: per vertex in parallel, the same bits (each vertex adds
// its triangles in triangle order either way).
std::vector<Vec3> vertex_normals(const Mesh& mesh);
std::vector<Vec3> vertex_normals(const Mesh& mesh, const Adjacency& adjacency);
Vec3 vertex_normal(const Mesh& mesh, const Adjacency& adjacency, Index v);

// s_i of eq. 6: one third of the total area of the triangles around vertex i.
// With the connectivity: per vertex in parallel, the same bits (vertex_area
// adds a vertex's triangles in triangle order, as the scatter does).
std::vector<double> vertex_areas(const Mesh& mesh);
std::vector<double> vertex_areas(const Mesh& mesh, const Adjacency& adjacency);
double vertex_area(const Mesh& mesh, const Adjacency& adjacency, Index v);

}  // namespace tpdm
