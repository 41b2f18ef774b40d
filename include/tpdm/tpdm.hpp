// The whole public API of tpdm. Internals (kernels, workspaces) live in src/;
// include/tpdm/detail/ holds what public types are made of.
#pragma once

// Meshes: the type, reading and writing, outputs that never lose a file.
#include "tpdm/error.hpp"
#include "tpdm/io.hpp"
#include "tpdm/mesh.hpp"
#include "tpdm/output.hpp"

// The paper's pipeline (Section 3), one stage each.
#include "tpdm/adjacency.hpp"
#include "tpdm/curvature_tensor.hpp"  // eq. 1
#include "tpdm/matching.hpp"          // Sec. 3.1
#include "tpdm/tensor_distance.hpp"   // eq. 2, 3
#include "tpdm/roughness.hpp"         // eq. 4, 5
#include "tpdm/pooling.hpp"           // eq. 6
#include "tpdm/psychometric.hpp"      // eq. 7
#include "tpdm/components.hpp"        // Sec. 4.1
#include "tpdm/compare.hpp"           // all of it

// Around it: statistics, classical distances, maps, distortions, the paper's
// applications (Sec. 4.2), many pairs, subjective databases, results as text.
#include "tpdm/applications.hpp"
#include "tpdm/batch.hpp"
#include "tpdm/colormap.hpp"
#include "tpdm/distance_map.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/evaluation.hpp"
#include "tpdm/fmpd.hpp"
#include "tpdm/huge_pages.hpp"
#include "tpdm/metrics.hpp"
#include "tpdm/msdm2.hpp"
#include "tpdm/parallel.hpp"
#include "tpdm/records.hpp"
#include "tpdm/render.hpp"
#include "tpdm/report.hpp"
#include "tpdm/statistics.hpp"
#include "tpdm/surface_distance.hpp"
#include "tpdm/validation.hpp"
#include "tpdm/version.hpp"
