#include "ball_share.hpp"

#include <cstdio>
#include <vector>

#include "tpdm/error.hpp"

namespace tpdm::detail {

BallShare ball_share(const Mesh& mesh, const Adjacency& adjacency, double radius) {
  const std::size_t n = mesh.points.size();
  auto used = [&](std::size_t v) { return adjacency.ring_offset[v + 1] > adjacency.ring_offset[v]; };
  std::vector<Index> samples;
  std::size_t nused = 0;
  for (std::size_t v = 0; v < n; ++v) nused += used(v);
  if (nused == 0) return {};
  for (int k = 0; k < kBallShareSamples; ++k)  // the first vertex with an edge from k n / samples on
    for (std::size_t v = k * n / kBallShareSamples; v < n; ++v)
      if (used(v)) {
        samples.push_back(static_cast<Index>(v));
        break;
      }
  const double r2 = radius * radius;
  std::vector<std::uint8_t> seen(n, 0);
  std::vector<Index> queue;
  double total = 0;
  for (Index c : samples) {
    queue.assign(1, c);
    seen[c] = 1;
    for (std::size_t head = 0; head < queue.size(); ++head)
      for (Index w : adjacency.neighbours(queue[head]))
        if (!seen[w] && (mesh.points[w] - mesh.points[c]).squaredNorm() < r2) {
          seen[w] = 1;
          queue.push_back(w);
        }
    for (Index v : queue) seen[v] = 0;
    total += static_cast<double>(queue.size());
  }
  const double ball = total / static_cast<double>(samples.size());
  return {ball / static_cast<double>(nused), ball * static_cast<double>(nused)};
}

std::string check_ball_share(const Mesh& mesh, const Adjacency& adjacency, double radius, const std::string& what,
                             const std::string& remedy) {
  const BallShare b = ball_share(mesh, adjacency, radius);
  if (!(b.share > kBallShareWarning)) return "";
  char text[512];
  std::snprintf(text, sizeof text,
                "%s (radius %.6g) holds %.0f%% of the mesh's vertices, so the balls are not local (a vertex "
                "or a part far from the rest, or meshes of different sizes?)",
                what.c_str(), radius, 100 * b.share);
  if (b.visits > kBallVisitsMax) {
    char more[256];
    std::snprintf(more, sizeof more, "; the walks would visit about %.1e vertices (hours): %s", b.visits,
                  remedy.c_str());
    throw Error(ErrorCode::bad_input, std::string(text) + more);
  }
  return text;
}

}  // namespace tpdm::detail
