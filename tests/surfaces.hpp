// Analytic test surfaces, generated in the tests (no files needed).
#pragma once

#include "tpdm/mesh.hpp"

namespace tpdm::test {

// Sphere of radius R: icosahedron subdivided `levels` times, projected.
Mesh icosphere(double R, int levels);

// Sphere of radius R as a latitude-longitude grid (alternate rows offset by
// half a cell) closed by two pole fans.
Mesh uv_sphere(double R, int n_lat, int n_lon);

// Open cylinder of radius R along z, from z = 0 to z = height.
Mesh cylinder(double R, double height, int around, int along);

// Torus: ring radius R, tube radius r; u around the z axis, v around the tube
// (nv even). `phase` shifts both parameters by a fraction of a cell
// (re-triangulation); `tube`, when given, multiplies r at (u, v) (bumps).
Mesh torus(double R, double r, int nu, int nv, double phase = 0.0, double (*tube)(double u, double v) = nullptr);

// Upper hemisphere z >= 0 of radius R, open at the equator (lat-long grid
// with a pole fan).
Mesh hemisphere(double R, int n_lat, int n_lon);

// A fan of n triangles around vertex 0 (the hub, at height h) to the unit
// circle's n vertices in z = 0: a flat disk when h = 0, else a cone; n
// slivers when n is large.
Mesh fan(int n, double h);

// `m` with one more triangle, of side 0.01, at (x, 0, 0): a stray part far
// from the rest (a scan's), which makes the box far larger than the surface.
Mesh with_far_triangle(Mesh m, double x);

// Closest point on the torus surface, for checks of the directions.
Vec3 torus_u_direction(const Vec3& p);  // along the ring (around z)

}  // namespace tpdm::test
