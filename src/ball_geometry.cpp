// Exact clipping of edges and triangles by the ball of eq. 1.
#include "clones.hpp"
#include "ball_geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace tpdm {

namespace {

struct P2 {
  double x, y;
};
inline double cross(P2 a, P2 b) { return a.x * b.y - a.y * b.x; }
inline double dot(P2 a, P2 b) { return a.x * b.x + a.y * b.y; }
inline double norm2(P2 a) { return a.x * a.x + a.y * a.y; }

// Area of the counter-clockwise triangle p[0..2] inside the disk of squared
// radius R2 centred at the origin. Walks the edges once: the parts inside
// are fan triangles from the origin, and each arc from an exit point to the
// next entry point adds a sector (one atan2 per arc).
double triangle_disk_area(const P2 p[3], double R2) {
  // A vertex on the circle up to rounding counts as inside, so that no arc
  // runs between two nearly equal points on either side of it.
  bool in[3];
  int inside = 0;
  for (int k = 0; k < 3; ++k) inside += in[k] = norm2(p[k]) <= R2 * (1 + 1e-12);
  if (inside == 3) return 0.5 * (cross(p[0], p[1]) + cross(p[1], p[2]) + cross(p[2], p[0]));

  // Whether the centre lies in the triangle (on its boundary counts). If not,
  // the triangle is seen from the centre under less than pi, and so is every
  // arc: a negative angle is rounding, not a turn of nearly 2 pi.
  const bool contains = cross(p[0], p[1]) >= 0 && cross(p[1], p[2]) >= 0 && cross(p[2], p[0]) >= 0;
  double area = 0;
  bool have_exit = false, have_first_entry = false;
  P2 exit{}, first_entry{};
  double sectors = 0;  // sum of swept angles
  auto arc = [&](P2 from, P2 to) {
    double theta = std::atan2(cross(from, to), dot(from, to));
    if (theta < 0) theta = contains ? theta + 2 * std::numbers::pi : 0.0;
    sectors += theta;
  };
  auto enter = [&](P2 y) {
    if (have_exit) arc(exit, y);
    else if (!have_first_entry) {
      first_entry = y;
      have_first_entry = true;
    }
    have_exit = false;
  };
  for (int k = 0; k < 3; ++k) {
    const P2 A = p[k], B = p[(k + 1) % 3];
    const P2 D{B.x - A.x, B.y - A.y};
    const double a = norm2(D);
    const double b = dot(A, D);
    const double c = norm2(A) - R2;
    const double disc = b * b - a * c;
    if (in[k] && in[(k + 1) % 3]) {
      area += 0.5 * cross(A, B);
      continue;
    }
    if (!(disc > 0) || a == 0) continue;  // outside -> outside, missing the disk
    const double s = std::sqrt(disc);
    const double t1u = (-b - s) / a, t2u = (-b + s) / a;
    const double t1 = std::clamp(t1u, 0.0, 1.0);
    const double t2 = std::clamp(t2u, 0.0, 1.0);
    const P2 Y{A.x + t1 * D.x, A.y + t1 * D.y};  // entry (A itself when A is inside)
    const P2 X{A.x + t2 * D.x, A.y + t2 * D.y};  // exit (B itself when B is inside)
    if (in[k]) {
      area += 0.5 * cross(A, X);
      exit = X;
      have_exit = true;
    } else if (in[(k + 1) % 3]) {
      enter(Y);
      area += 0.5 * cross(Y, B);
    } else if (t1u < 1 && t2u > 0 && t1 < t2) {
      // The edge crosses the disk (an end on the circle, outside by rounding, counts).
      enter(Y);
      area += 0.5 * cross(Y, X);
      exit = X;
      have_exit = true;
    }
  }
  if (have_exit && have_first_entry) arc(exit, first_entry);
  if (!have_exit && !have_first_entry && inside == 0) {
    // No crossing: the disk is inside the triangle or away from it.
    return contains ? std::numbers::pi * R2 : 0.0;
  }
  return std::max(0.0, area + 0.5 * R2 * sectors);
}

}  // namespace

double triangle_ball_area(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& e1, const Vec3& e2,
                          const Vec3& n, const Vec3& center, double radius) {
  const double d = (center - a).dot(n);
  const double R2 = radius * radius - d * d;
  if (!(R2 > 0)) return 0;
  // Coordinates in the plane relative to the centre's projection; the frame
  // is right-handed, so the triangle is counter-clockwise.
  P2 p[3];
  const Vec3* v[3] = {&a, &b, &c};
  for (int k = 0; k < 3; ++k) {
    const Vec3 q = *v[k] - center;
    p[k] = {q.dot(e1), q.dot(e2)};
  }
  return triangle_disk_area(p, R2);
}

double triangle_ball_area(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& center, double radius) {
  const Vec3 n = (b - a).cross(c - a);
  const double len = n.norm();
  if (len == 0) return 0;
  const Vec3 e1 = (b - a).normalized();
  const Vec3 un = n / len;
  return triangle_ball_area(a, b, c, e1, un.cross(e1), un, center, radius);
}

namespace {

// g(s) = asin(s) - s sqrt(1 - s^2) = sum_k 2 C(2k, k) / 4^k / (2k + 3) s^(2k + 3),
// the circular segment over rho^2. Nine terms hold it to rounding for s^2 <= 1/64.
constexpr int kSegmentTerms = 9;
constexpr double kSeriesLimit = 1.0 / 64;
constexpr std::array<double, kSegmentTerms> segment_coefficients() {
  std::array<double, kSegmentTerms> c{};
  c[0] = 2.0 / 3.0;
  for (int k = 1; k < kSegmentTerms; ++k)
    c[k] = c[k - 1] * (2.0 * k - 1) / (2.0 * k) * (2.0 * k + 1) / (2.0 * k + 3);
  return c;
}
constexpr auto kSegment = segment_coefficients();

// g(s) for s^2 = z <= 1/64: the polynomial in Estrin's form (short dependency chains).
inline double segment_series(double z) {
  const auto& c = kSegment;
  const double z2 = z * z, z4 = z2 * z2;
  const double p = (c[0] + c[1] * z) + z2 * (c[2] + c[3] * z) +
                   z4 * ((c[4] + c[5] * z) + z2 * (c[6] + c[7] * z) + z4 * c[8]);
  return p * z * std::sqrt(z);
}

double segment_asin(double z) {
  const double s = std::sqrt(std::min(z, 1.0));
  return std::asin(s) - s * std::sqrt(std::max(0.0, 1 - z));
}

// The part inside from its pieces (kernel and redo alike).
inline double cut_area_from(double polygon, double segment, double major, double rho2, double area) {
  const double value = polygon + segment + major * (3.14159265358979323846 * rho2 - 2 * segment);
  const double lo = value > 0 ? value : 0.0;
  return area > 0 ? (lo < area ? lo : area) : 0.0;
}

// What the kernel leaves, per triangle: redo 0 (done), 1 (the far edge cuts
// the disk: general clipping) or 2 (a long arc: asin), the pieces that a
// long arc needs, and the triangle's area.
struct Pieces {
  double* redo;
  double* polygon;
  double* major;
  double* rho2;
  double* z;
  double* area;
  static constexpr int count = 6;
};

// The kernel: lanes in, areas out. Clones for AVX-512, AVX2 and the baseline,
// picked at load time: no branches, and the operations are those of the
// scalar code in every width (no FMA), so the numbers are the same bits.
TPDM_CLONES
void cut_kernel(std::size_t n, const double* __restrict kx, const double* __restrict ky, const double* __restrict kz,
                const double* __restrict ix, const double* __restrict iy, const double* __restrict iz,
                const double* __restrict jx, const double* __restrict jy, const double* __restrict jz,
                const double* __restrict ti, const double* __restrict tj, const double* __restrict one, double cx,
                double cy, double cz, double r2, double* __restrict out, double* __restrict redo,
                double* __restrict polygon_out, double* __restrict major_out, double* __restrict rho2_out,
                double* __restrict z_out, double* __restrict area_out) {
  for (std::size_t m = 0; m < n; ++m) {
    // Area and unit normal from (p_i - p_k) x (p_j - p_k).
    const double ax = ix[m] - kx[m], ay = iy[m] - ky[m], az = iz[m] - kz[m];
    const double bx = jx[m] - kx[m], by = jy[m] - ky[m], bz = jz[m] - kz[m];
    const double fx = ay * bz - az * by, fy = az * bx - ax * bz, fz = ax * by - ay * bx;
    const double len = std::sqrt(fx * fx + fy * fy + fz * fz);
    const double inv = len > 0 ? 1 / len : 0.0;
    const double nx = fx * inv, ny = fy * inv, nz = fz * inv;
    const double area = 0.5 * len;
    // The far edge i-j of a lone vertex inside must miss the disk, or the
    // boundary has more than one arc.
    const double dx = jx[m] - ix[m], dy = jy[m] - iy[m], dz = jz[m] - iz[m];
    const double dd = dx * dx + dy * dy + dz * dz;
    const double mx = ix[m] - cx, my = iy[m] - cy, mz = iz[m] - cz;
    const double md = mx * dx + my * dy + mz * dz;
    const double d2i = mx * mx + my * my + mz * mz;
    const bool far = (one[m] > 0) & (md < 0) & (md > -dd) & (d2i * dd - md * md < r2 * dd);
    // The exit points X, Y on the crossing edges, from their ends inside.
    const bool one_in = one[m] > 0;
    const double si = one_in ? ti[m] : 1 - ti[m], sj = one_in ? tj[m] : 1 - tj[m];
    const double Xx = kx[m] + si * ax, Xy = ky[m] + si * ay, Xz = kz[m] + si * az;
    const double Yx = kx[m] + sj * bx, Yy = ky[m] + sj * by, Yz = kz[m] + sj * bz;
    const double polygon = area * (one_in ? ti[m] * tj[m] : 1 - (1 - ti[m]) * (1 - tj[m]));
    const double h = (cx - kx[m]) * nx + (cy - ky[m]) * ny + (cz - kz[m]) * nz;
    const double rho2 = r2 - h * h;
    const bool disk = rho2 > 0;
    const double ex = Xx - Yx, ey = Xy - Yy, ez = Xz - Yz;
    const double z = (ex * ex + ey * ey + ez * ez) * (0.25 / (disk ? rho2 : 1.0));
    const bool short_arc = z <= kSeriesLimit;
    const double segment = disk ? rho2 * segment_series(short_arc ? z : 0.0) : 0.0;
    // Which side of the chord the disk's centre lies on: (centre - M) is the
    // in-plane perpendicular from the chord's midpoint M plus a normal part.
    const double Mx = 0.5 * (Xx + Yx), My = 0.5 * (Xy + Yy), Mz = 0.5 * (Xz + Yz);
    const bool centre_on_k_side = (kx[m] - Mx) * (cx - Mx) + (ky[m] - My) * (cy - My) + (kz[m] - Mz) * (cz - Mz) > 0;
    // The arc lies away from a lone vertex inside, towards a lone vertex outside.
    const double major = disk & (one_in != centre_on_k_side) ? 1.0 : 0.0;
    out[m] = cut_area_from(polygon, segment, major, disk ? rho2 : 0.0, area);
    redo[m] = !(area > 0) ? 0.0 : far ? 1.0 : disk & !short_arc ? 2.0 : 0.0;
    polygon_out[m] = polygon;
    major_out[m] = major;
    rho2_out[m] = rho2;
    z_out[m] = z;
    area_out[m] = area;
  }
}

}  // namespace

TPDM_CLONES
void exit_parameters(std::size_t n, const double* __restrict b, const double* __restrict a,
                     const double* __restrict c, double* __restrict t) {
  for (std::size_t m = 0; m < n; ++m) t[m] = exit_parameter(b[m], a[m], c[m]);
}

void CutTriangleBatch::reserve(std::size_t n) {
  if (n <= capacity_) return;
  capacity_ = 2 * n;
  lanes_.assign(lane_count * capacity_, 0.0);
  pieces_.assign(Pieces::count * capacity_, 0.0);
}

void CutTriangleBatch::areas(std::size_t n, const Vec3& center, double radius, double* out, double* whole) {
  const double* l[lane_count];
  for (int k = 0; k < lane_count; ++k) l[k] = lane(k);
  double* p = pieces_.data();
  const std::size_t c = capacity_;
  const Pieces pc{p, p + c, p + 2 * c, p + 3 * c, p + 4 * c, p + 5 * c};
  cut_kernel(n, l[kx], l[ky], l[kz], l[ix], l[iy], l[iz], l[jx], l[jy], l[jz], l[ti], l[tj], l[one], center[0],
             center[1], center[2], radius * radius, out, pc.redo, pc.polygon, pc.major, pc.rho2, pc.z, pc.area);
  for (std::size_t m = 0; m < n; ++m) {
    if (pc.redo[m] == 1)
      out[m] = triangle_ball_area(Vec3(l[kx][m], l[ky][m], l[kz][m]), Vec3(l[ix][m], l[iy][m], l[iz][m]),
                                  Vec3(l[jx][m], l[jy][m], l[jz][m]), center, radius);
    else if (pc.redo[m] == 2)
      out[m] = cut_area_from(pc.polygon[m], pc.rho2[m] * segment_asin(pc.z[m]), pc.major[m], pc.rho2[m], pc.area[m]);
  }
  if (whole) std::copy_n(pc.area, n, whole);
}

double cut_triangle_ball_area(const Vec3& pk, const Vec3& pi, const Vec3& pj, bool one_inside, double t_i,
                              double t_j, const Vec3& center, double radius) {
  thread_local CutTriangleBatch batch;
  batch.reserve(1);
  batch.set(0, pk, pi, pj, one_inside, t_i, t_j);
  double out = 0;
  batch.areas(1, center, radius, &out);
  return out;
}

double cut_triangle_ball_area(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& center, double radius) {
  const Vec3 n = (b - a).cross(c - a);
  const double len = n.norm();
  if (len == 0) return 0;
  const Vec3* p[3] = {&a, &b, &c};
  const double r2 = radius * radius;
  double d2[3];
  for (int m = 0; m < 3; ++m) d2[m] = (*p[m] - center).squaredNorm();
  const int mask = (d2[0] <= r2) | (d2[1] <= r2) << 1 | (d2[2] <= r2) << 2;
  if (mask == 7) return 0.5 * len;
  if (mask == 0) return triangle_ball_area(a, b, c, center, radius);
  const auto [k, one] = lone_vertex(mask);
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  // Exit parameters of edges k-i and k-j from their ends inside.
  auto exit_from = [&](int from, int to) { return exit_parameter(exit_terms(*p[from], *p[to], center, r2)); };
  const double t_i = one ? exit_from(k, i) : exit_from(i, k);
  const double t_j = one ? exit_from(k, j) : exit_from(j, k);
  return cut_triangle_ball_area(*p[k], *p[i], *p[j], one, t_i, t_j, center, radius);
}

double segment_ball_length(const Vec3& p, const Vec3& q, const Vec3& center, double radius) {
  const Vec3 d = q - p;
  const double a = d.squaredNorm();
  if (a == 0) return 0;
  const Vec3 m = p - center;
  const double b = m.dot(d);
  const double c = m.squaredNorm() - radius * radius;
  const double disc = b * b - a * c;
  if (disc <= 0) return 0;
  const double s = std::sqrt(disc);
  const double t0 = std::clamp((-b - s) / a, 0.0, 1.0);
  const double t1 = std::clamp((-b + s) / a, 0.0, 1.0);
  return (t1 - t0) * std::sqrt(a);
}

}  // namespace tpdm
