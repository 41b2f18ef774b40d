// Balls that hold most of a mesh (internal): the radii of eq. 1 and of
// MSDM2 are fractions of the mesh's box, and a vertex or a part far from the
// rest (a stray triangle of a scan) makes that box far larger than the
// surface. Every ball then holds most of the mesh: the curvature is no longer
// local, and one walk per vertex takes the square of the vertices (hours at
// 1M). Estimated before the walks, from a few of them.
#pragma once

#include <string>

#include "tpdm/adjacency.hpp"
#include "tpdm/mesh.hpp"

namespace tpdm::detail {

// Past this share of the vertices in a ball, a warning (check_ball_share).
inline constexpr double kBallShareWarning = 0.25;
// Past this many vertex visits of all the walks together (about 12 minutes on
// 2 cores), with balls past kBallShareWarning, an error instead.
inline constexpr double kBallVisitsMax = 1e11;
// The balls walked for the estimate, from vertices spread over the mesh.
inline constexpr int kBallShareSamples = 16;

struct BallShare {
  double share = 0;   // the mean share of the vertices (those with an edge) in a ball of the samples
  double visits = 0;  // those vertices times the mean ball: what a walk per vertex visits
};

// The vertices a ball of `radius` reaches from a vertex through edges whose
// ends lie inside (the walks' vertices), averaged over kBallShareSamples
// vertices with an edge, spread over the mesh.
BallShare ball_share(const Mesh& mesh, const Adjacency& adjacency, double radius);

// "" where the balls are local; a warning where a ball holds more than
// kBallShareWarning of the vertices; an Error (bad_input) where it does and
// the walks would visit more than kBallVisitsMax vertices. `what` names the
// balls ("reference mesh: a curvature ball"), `remedy` what to change.
std::string check_ball_share(const Mesh& mesh, const Adjacency& adjacency, double radius, const std::string& what,
                             const std::string& remedy);

}  // namespace tpdm::detail
