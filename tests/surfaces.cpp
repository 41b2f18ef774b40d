#include "surfaces.hpp"

#include <cmath>
#include <map>
#include <numbers>

namespace tpdm::test {

namespace {
constexpr double pi = std::numbers::pi;

// Triangles of a grid of rows of `nu` vertices (row j at j * nu), alternate
// rows offset by half a cell; `quad_rows` bands, the last one joining the
// last row to row 0 when `wrap` (the row count is then even).
void add_offset_grid(Mesh& m, int nu, int quad_rows, bool wrap) {
  const int rows = wrap ? quad_rows : quad_rows + 1;
  auto id = [&](int i, int j) { return static_cast<Index>((j % rows) * nu + (i % nu)); };
  for (int j = 0; j < quad_rows; ++j)
    for (int i = 0; i < nu; ++i) {
      if (j % 2 == 0) {
        m.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        m.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
}

}  // namespace

Mesh icosphere(double R, int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  Mesh m;
  m.points = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  m.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (Vec3& p : m.points) p.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.points.push_back((m.points[a] + m.points[b]).normalized());
      const Index id = static_cast<Index>(m.points.size() - 1);
      mid.emplace(key, id);
      return id;
    };
    std::vector<Triangle> next;
    for (const Triangle& f : m.triangles) {
      const Index a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({f[1], b, a});
      next.push_back({f[2], c, b});
      next.push_back({a, b, c});
    }
    m.triangles = std::move(next);
  }
  for (Vec3& p : m.points) p *= R;
  return m;
}

Mesh cylinder(double R, double height, int around, int along) {
  Mesh m;
  for (int j = 0; j <= along; ++j)
    for (int i = 0; i < around; ++i) {
      // Alternate rows are offset by half a cell, so that the triangles are near equilateral.
      const double a = 2 * pi * (i + 0.5 * (j % 2)) / around;
      m.points.emplace_back(R * std::cos(a), R * std::sin(a), height * j / along);
    }
  add_offset_grid(m, around, along, false);
  return m;
}

Mesh fan(int n, double h) {
  Mesh m;
  m.points.emplace_back(0, 0, h);
  for (int i = 0; i < n; ++i) m.points.emplace_back(std::cos(2 * pi * i / n), std::sin(2 * pi * i / n), 0);
  for (int i = 0; i < n; ++i) m.triangles.push_back({0, static_cast<Index>(1 + i), static_cast<Index>(1 + (i + 1) % n)});
  return m;
}

Mesh with_far_triangle(Mesh m, double x) {
  const Index n = static_cast<Index>(m.points.size());
  m.points.insert(m.points.end(), {Vec3(x, 0, 0), Vec3(x, 0.01, 0), Vec3(x, 0, 0.01)});
  m.triangles.push_back({n, n + 1, n + 2});
  return m;
}

Mesh torus(double R, double r, int nu, int nv, double phase, double (*tube)(double u, double v)) {
  Mesh m;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double u = 2 * pi * (i + phase + 0.5 * (j % 2)) / nu;
      const double v = 2 * pi * (j + phase) / nv;
      const double rt = tube ? r * tube(u, v) : r;
      m.points.emplace_back((R + rt * std::cos(v)) * std::cos(u), (R + rt * std::cos(v)) * std::sin(u), rt * std::sin(v));
    }
  add_offset_grid(m, nu, nv, true);
  return m;
}

namespace {

// North pole, then `rings` rings of n_lon vertices at polar angles
// theta_step * j (alternate rings offset by half a cell), a fan at the pole,
// bands between rings, and a south pole fan when `south` is set.
Mesh polar_grid(double R, int rings, double theta_step, int n_lon, bool south) {
  Mesh m;
  m.points.emplace_back(0, 0, R);
  for (int j = 1; j <= rings; ++j) {
    const double theta = theta_step * j;
    for (int i = 0; i < n_lon; ++i) {
      const double phi = 2 * pi * (i + 0.5 * (j % 2)) / n_lon;
      m.points.emplace_back(R * std::sin(theta) * std::cos(phi), R * std::sin(theta) * std::sin(phi),
                            R * std::cos(theta));
    }
  }
  auto id = [&](int i, int j) { return static_cast<Index>(1 + (j - 1) * n_lon + (i % n_lon)); };
  for (int i = 0; i < n_lon; ++i) m.triangles.push_back({0, id(i, 1), id(i + 1, 1)});
  for (int j = 1; j < rings; ++j)
    for (int i = 0; i < n_lon; ++i) {
      if (j % 2 == 0) {
        m.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j)});
        m.triangles.push_back({id(i + 1, j), id(i, j + 1), id(i + 1, j + 1)});
      } else {
        m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
        m.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
      }
    }
  if (south) {
    m.points.emplace_back(0, 0, -R);
    const Index s = static_cast<Index>(m.points.size() - 1);
    for (int i = 0; i < n_lon; ++i) m.triangles.push_back({s, id(i + 1, rings), id(i, rings)});
  }
  return m;
}

}  // namespace

Mesh hemisphere(double R, int n_lat, int n_lon) { return polar_grid(R, n_lat, 0.5 * pi / n_lat, n_lon, false); }

Mesh uv_sphere(double R, int n_lat, int n_lon) { return polar_grid(R, n_lat - 1, pi / n_lat, n_lon, true); }

Vec3 torus_u_direction(const Vec3& p) { return Vec3(-p[1], p[0], 0).normalized(); }

}  // namespace tpdm::test
