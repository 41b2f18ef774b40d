// Pictures of distance maps: a software rasteriser (render.hpp).
//
// Each panel is drawn in a supersampled buffer in two passes. The first
// rasterises every triangle in parallel and keeps, per sample, the smallest
// (depth, triangle index) key with an atomic minimum: the nearest triangle,
// ties to the smaller index, whatever the order the threads took. The second
// colours each sample from its triangle: the values interpolated at the
// sample, then the colour map, times a headlight's shading of the
// interpolated vertex normals. The buffer is then averaged down.
#include "tpdm/render.hpp"

// Debian's libstb-dev: the PNG writer and a small bitmap font.
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <stb/stb_easy_font.h>
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>

#include "tpdm/error.hpp"
#include "tpdm/output.hpp"

namespace tpdm {

namespace {

constexpr std::uint64_t kEmpty = std::numeric_limits<std::uint64_t>::max();
constexpr Rgb kBackground = {255, 255, 255};
constexpr Rgb kInk = {30, 30, 30};
constexpr double kGrey = 0.78;

struct Camera {
  Vec3 centre, right, up, toward;  // toward: from the centre to the eye
  double scale = 1;                // pixels per unit, before supersampling
};

// The camera of a view, fitted to the used vertices of `mesh` as the view
// shows them (their projected box, centred) in a panel of pw x ph pixels.
Camera camera_for(View view, const Mesh& mesh, int pw, int ph) {
  Vec3 toward(0, 0, 1), up(0, 1, 0);
  switch (view) {
    case View::front: toward = {0, 0, 1}; break;
    case View::back: toward = {0, 0, -1}; break;
    case View::left: toward = {-1, 0, 0}; break;
    case View::right: toward = {1, 0, 0}; break;
    case View::top: toward = {0, 1, 0}, up = {0, 0, -1}; break;
    case View::bottom: toward = {0, -1, 0}, up = {0, 0, 1}; break;
    case View::iso:
    case View::all: toward = Vec3(1, 1, 1).normalized(); break;
  }
  Camera c;
  c.toward = toward;
  c.right = up.cross(toward).normalized();
  c.up = toward.cross(c.right);
  const BoundingBox box = bounding_box(mesh);
  const std::vector<std::uint8_t> used = referenced_vertices(mesh);
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
    if (used[v]) {
      const Vec3 d = mesh.points[v] - box.center();
      x0 = std::min(x0, d.dot(c.right)), x1 = std::max(x1, d.dot(c.right));
      y0 = std::min(y0, d.dot(c.up)), y1 = std::max(y1, d.dot(c.up));
    }
  if (!(x0 <= x1)) x0 = x1 = y0 = y1 = 0;
  c.centre = box.center() + 0.5 * (x0 + x1) * c.right + 0.5 * (y0 + y1) * c.up;
  const double w = x1 - x0, h = y1 - y0;
  c.scale = w > 0 || h > 0 ? 0.94 * std::min(w > 0 ? pw / w : INFINITY, h > 0 ? ph / h : INFINITY) : 1.0;
  return c;
}

// Depth keys that sort nearest first: float of -depth, as an ordered integer.
inline std::uint32_t depth_key(double depth) {
  const auto u = std::bit_cast<std::uint32_t>(static_cast<float>(-depth));
  return u >> 31 ? ~u : u | 0x80000000u;
}

// Text: stb_easy_font's quads, scaled by an integer factor, printable ASCII only.
std::string printable(std::string_view text) {
  std::string s;
  for (char c : text) s += c >= 32 && c < 127 ? c : '?';
  return s;
}

int text_width(const std::string& text, int scale) {
  std::string t = printable(text);
  return stb_easy_font_width(t.data()) * scale;
}

int text_height(int scale) { return 7 * scale; }

void fill(Image& img, int x0, int y0, int x1, int y1, Rgb c) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, img.width), y1 = std::min(y1, img.height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      std::uint8_t* p = img.rgb.data() + 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x));
      p[0] = c[0], p[1] = c[1], p[2] = c[2];
    }
}

void draw_text(Image& img, int x, int y, const std::string& text, int scale, Rgb c = kInk) {
  std::string t = printable(text);
  static thread_local std::vector<char> buffer(1 << 18);
  unsigned char colour[4] = {c[0], c[1], c[2], 255};
  const int quads = stb_easy_font_print(0, 0, t.data(), colour, buffer.data(), static_cast<int>(buffer.size()));
  for (int q = 0; q < quads; ++q) {
    const float* v = reinterpret_cast<const float*>(buffer.data() + 64 * q);  // 4 vertices of 16 bytes: x, y, z, rgba
    float xa = v[0], xb = v[0], ya = v[1], yb = v[1];
    for (int k = 1; k < 4; ++k) {
      xa = std::min(xa, v[4 * k]), xb = std::max(xb, v[4 * k]);
      ya = std::min(ya, v[4 * k + 1]), yb = std::max(yb, v[4 * k + 1]);
    }
    fill(img, x + static_cast<int>(std::lround(xa * scale)), y + static_cast<int>(std::lround(ya * scale)),
         x + static_cast<int>(std::lround(xb * scale)), y + static_cast<int>(std::lround(yb * scale)), c);
  }
}

void draw_text_centred(Image& img, int cx, int y, const std::string& text, int scale) {
  draw_text(img, cx - text_width(text, scale) / 2, y, text, scale);
}

std::string number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

// One panel at (x0, y0) of pw x ph pixels: the mesh through the camera,
// coloured by `values` between lo and hi (grey when values is empty).
void draw_panel(Image& img, int x0, int y0, int pw, int ph, const Mesh& mesh, std::span<const double> values,
                const Camera& cam, Colormap map, double lo, double hi, int ss) {
  if (pw <= 0 || ph <= 0) return;
  const int W = pw * ss, H = ph * ss;
  const std::size_t nv = mesh.points.size(), nf = mesh.triangles.size();
  // Screen positions (x right, y down, in samples) and depths (larger: nearer).
  std::vector<double> sx(nv), sy(nv), sz(nv);
  const double s = cam.scale * ss;
#pragma omp parallel for schedule(static)
  for (std::size_t v = 0; v < nv; ++v) {
    const Vec3 d = mesh.points[v] - cam.centre;
    sx[v] = 0.5 * W + s * d.dot(cam.right);
    sy[v] = 0.5 * H - s * d.dot(cam.up);
    sz[v] = d.dot(cam.toward);
  }
  std::vector<std::uint64_t> key(static_cast<std::size_t>(W) * static_cast<std::size_t>(H), kEmpty);
  // Edge function of sample (px, py) against edge a -> b.
  auto edge = [](double ax, double ay, double bx, double by, double px, double py) {
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
  };
#pragma omp parallel for schedule(dynamic, 2048)
  for (std::size_t f = 0; f < nf; ++f) {
    const Triangle& t = mesh.triangles[f];
    const double ax = sx[t[0]], ay = sy[t[0]], bx = sx[t[1]], by = sy[t[1]], cx = sx[t[2]], cy = sy[t[2]];
    const double area = edge(ax, ay, bx, by, cx, cy);
    if (!(std::abs(area) > 0)) continue;
    const int xa = std::max(0, static_cast<int>(std::ceil(std::min({ax, bx, cx}) - 0.5)));
    const int xb = std::min(W - 1, static_cast<int>(std::floor(std::max({ax, bx, cx}) - 0.5)));
    const int ya = std::max(0, static_cast<int>(std::ceil(std::min({ay, by, cy}) - 0.5)));
    const int yb = std::min(H - 1, static_cast<int>(std::floor(std::max({ay, by, cy}) - 0.5)));
    const double inv = 1.0 / area;
    for (int y = ya; y <= yb; ++y)
      for (int x = xa; x <= xb; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double w0 = edge(bx, by, cx, cy, px, py) * inv, w1 = edge(cx, cy, ax, ay, px, py) * inv,
                     w2 = edge(ax, ay, bx, by, px, py) * inv;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double depth = w0 * sz[t[0]] + w1 * sz[t[1]] + w2 * sz[t[2]];
        const std::uint64_t k = (std::uint64_t{depth_key(depth)} << 32) | static_cast<std::uint32_t>(f);
        std::atomic_ref<std::uint64_t> slot(key[static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x)]);
        std::uint64_t old = slot.load(std::memory_order_relaxed);
        while (k < old && !slot.compare_exchange_weak(old, k, std::memory_order_relaxed)) {
        }
      }
  }
  // The colour of each sample, then the panel's pixels as the mean of their samples.
  const std::vector<Vec3> normal = vertex_normals(mesh);
  const double span = hi - lo;
  std::vector<Rgb> sample(key.size());
#pragma omp parallel for schedule(static)
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x);
      if (key[i] == kEmpty) {
        sample[i] = kBackground;
        continue;
      }
      const Triangle& t = mesh.triangles[key[i] & 0xFFFFFFFFu];
      const double ax = sx[t[0]], ay = sy[t[0]], bx = sx[t[1]], by = sy[t[1]], cx = sx[t[2]], cy = sy[t[2]];
      const double inv = 1.0 / edge(ax, ay, bx, by, cx, cy);
      const double px = x + 0.5, py = y + 0.5;
      const double w[3] = {edge(bx, by, cx, cy, px, py) * inv, edge(cx, cy, ax, ay, px, py) * inv,
                           edge(ax, ay, bx, by, px, py) * inv};
      Vec3 n = w[0] * normal[t[0]] + w[1] * normal[t[1]] + w[2] * normal[t[2]];
      if (!(n.squaredNorm() > 0)) n = area_vector(mesh, t);
      const double len = n.norm();
      const double shade = len > 0 ? std::abs(n.dot(cam.toward)) / len : 1.0;  // a headlight, both sides lit
      const double light = 0.35 + 0.65 * shade;
      Rgb c;
      if (values.empty()) {
        const auto g = static_cast<std::uint8_t>(std::lround(255 * kGrey * light));
        c = {g, g, g};
      } else {
        const double value = w[0] * values[t[0]] + w[1] * values[t[1]] + w[2] * values[t[2]];
        const Rgb base = colour_of(map, span > 0 ? (value - lo) / span : 0.0);
        for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>(std::lround(base[k] * light));
      }
      sample[i] = c;
    }
  const int n = ss * ss;
#pragma omp parallel for schedule(static)
  for (int y = 0; y < ph; ++y)
    for (int x = 0; x < pw; ++x) {
      int sum[3] = {0, 0, 0};
      for (int j = 0; j < ss; ++j)
        for (int i = 0; i < ss; ++i) {
          const Rgb& c = sample[static_cast<std::size_t>(y * ss + j) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x * ss + i)];
          for (int k = 0; k < 3; ++k) sum[k] += c[k];
        }
      const int ix = x0 + x, iy = y0 + y;
      if (ix < 0 || iy < 0 || ix >= img.width || iy >= img.height) continue;
      std::uint8_t* p = img.rgb.data() + 3 * (static_cast<std::size_t>(iy) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(ix));
      for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>((sum[k] + n / 2) / n);
    }
}

// The colour bar across the bottom strip starting at y: the gradient, its
// ends and middle labelled, the name of the values under it.
void draw_colour_bar(Image& img, int y, int bar_height, int scale, Colormap map, double lo, double hi,
                     const std::string& name) {
  const int x0 = img.width / 5, x1 = img.width - img.width / 5;
  for (int x = x0; x < x1; ++x) fill(img, x, y, x + 1, y + bar_height, colour_of(map, double(x - x0) / std::max(1, x1 - x0 - 1)));
  const int ty = y + bar_height + scale * 2;
  draw_text_centred(img, x0, ty, number(lo), scale);
  draw_text_centred(img, (x0 + x1) / 2, ty, number(0.5 * (lo + hi)), scale);
  draw_text_centred(img, x1, ty, number(hi), scale);
  draw_text_centred(img, (x0 + x1) / 2, ty + text_height(scale) + scale * 3, name, scale);
}

struct Layout {
  int scale, margin, top, bottom, bar_height;  // text scale, margin, title strip, colour bar strip
};

Layout layout_of(const RenderOptions& o) {
  Layout l;
  l.scale = std::max(1, std::min(o.width, o.height) / 350);
  l.margin = std::max(4, o.height / 80);
  l.top = o.title.empty() ? l.margin : 2 * l.margin + text_height(l.scale);
  l.bar_height = std::max(6, o.height / 40);
  l.bottom = o.colour_bar ? l.bar_height + 2 * text_height(l.scale) + 8 * l.scale + 2 * l.margin : l.margin;
  return l;
}

Image blank(const RenderOptions& o) {
  Image img;
  img.width = o.width;
  img.height = o.height;
  img.rgb.assign(3 * static_cast<std::size_t>(o.width) * static_cast<std::size_t>(o.height), 255);
  return img;
}

// The range of the colour bar: the options', else min(0, min) to the maximum.
void value_range(std::span<const double> values, const RenderOptions& o, double& lo, double& hi) {
  double mn = 0, mx = 0;
  bool any = false;
  for (double v : values)
    if (std::isfinite(v)) {
      mn = any ? std::min(mn, v) : v;
      mx = any ? std::max(mx, v) : v;
      any = true;
    }
  lo = o.lo ? *o.lo : std::min(0.0, mn);
  hi = o.hi ? *o.hi : mx;
  if (!(hi > lo)) hi = lo + 1;
}

void finish(Image& img, const RenderOptions& o, const Layout& l, double lo, double hi, bool bar) {
  if (!o.title.empty()) draw_text_centred(img, img.width / 2, l.margin, o.title, l.scale);
  if (bar && o.colour_bar)
    draw_colour_bar(img, img.height - l.bottom + l.margin, l.bar_height, l.scale, o.colormap, lo, hi, o.value_name);
}

}  // namespace

std::optional<View> parse_view(std::string_view name) {
  for (View v : {View::front, View::back, View::left, View::right, View::top, View::bottom, View::iso, View::all})
    if (name == view_name(v)) return v;
  return std::nullopt;
}

const char* view_name(View view) {
  switch (view) {
    case View::front: return "front";
    case View::back: return "back";
    case View::left: return "left";
    case View::right: return "right";
    case View::top: return "top";
    case View::bottom: return "bottom";
    case View::iso: return "iso";
    case View::all: return "all";
  }
  return "?";
}

void validate(const RenderOptions& o) {
  if (o.width < 64 || o.width > 8192 || o.height < 64 || o.height > 8192)
    throw Error(ErrorCode::usage, "picture size must be within 64 to 8192 pixels each way");
  if (o.supersample < 1 || o.supersample > 4) throw Error(ErrorCode::usage, "supersampling must be 1 to 4");
  if ((o.lo && !std::isfinite(*o.lo)) || (o.hi && !std::isfinite(*o.hi)) || (o.lo && o.hi && !(*o.lo < *o.hi)))
    throw Error(ErrorCode::usage, "the colour range needs finite LO < HI");
}

Image render_map(const Mesh& mesh, std::span<const double> values, const RenderOptions& o) {
  validate(o);
  if (!values.empty() && values.size() != mesh.points.size())
    throw Error(ErrorCode::usage, "one value per vertex is needed to colour a mesh");
  Image img = blank(o);
  const Layout l = layout_of(o);
  double lo, hi;
  value_range(values, o, lo, hi);
  const int area_h = o.height - l.top - l.bottom;
  if (o.view == View::all) {
    // A grid of 4 x 2 cells: the seven views, each named.
    const View views[7] = {View::front, View::back, View::left, View::right, View::top, View::bottom, View::iso};
    const int cw = (o.width - 2 * l.margin) / 4, ch = area_h / 2;
    const int label = text_height(l.scale) + l.margin;
    for (int k = 0; k < 7; ++k) {
      const int cx = l.margin + (k % 4) * cw, cy = l.top + (k / 4) * ch;
      draw_text_centred(img, cx + cw / 2, cy, view_name(views[k]), l.scale);
      const Camera cam = camera_for(views[k], mesh, cw, ch - label);
      draw_panel(img, cx, cy + label, cw, ch - label, mesh, values, cam, o.colormap, lo, hi, o.supersample);
    }
  } else {
    const int pw = o.width - 2 * l.margin;
    const Camera cam = camera_for(o.view, mesh, pw, area_h);
    draw_panel(img, l.margin, l.top, pw, area_h, mesh, values, cam, o.colormap, lo, hi, o.supersample);
  }
  finish(img, o, l, lo, hi, !values.empty());
  return img;
}

Image render_side_by_side(const Mesh& reference, const Mesh& distorted, std::span<const double> values,
                          const RenderOptions& o) {
  validate(o);
  if (values.size() != reference.points.size())
    throw Error(ErrorCode::usage, "one value per reference vertex is needed to colour the map");
  Image img = blank(o);
  const Layout l = layout_of(o);
  double lo, hi;
  value_range(values, o, lo, hi);
  const View view = o.view == View::all ? View::iso : o.view;
  const int pw = (o.width - 2 * l.margin) / 3, label = text_height(l.scale) + l.margin;
  const int ph = o.height - l.top - l.bottom - label;
  const Camera cam = camera_for(view, reference, pw, ph);  // one camera: the panels line up
  const char* names[3] = {"reference", "distorted", nullptr};
  for (int k = 0; k < 3; ++k) {
    const int x = l.margin + k * pw;
    draw_text_centred(img, x + pw / 2, l.top, names[k] ? names[k] : o.value_name, l.scale);
    const Mesh& m = k == 1 ? distorted : reference;
    draw_panel(img, x, l.top + label, pw, ph, m, k == 2 ? values : std::span<const double>{}, cam, o.colormap, lo, hi,
               o.supersample);
  }
  finish(img, o, l, lo, hi, true);
  return img;
}

std::string encode_png(const Image& img) {
  std::string out;
  auto sink = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
  };
  if (!stbi_write_png_to_func(sink, &out, img.width, img.height, 3, img.rgb.data(), 3 * img.width))
    throw Error(ErrorCode::internal, "PNG encoding failed");
  return out;
}

void write_png(const Image& img, const std::string& path) { write_file_atomic(path, encode_png(img)); }

}  // namespace tpdm
