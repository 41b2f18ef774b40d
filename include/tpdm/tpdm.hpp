// The whole public API of tpdm.
#pragma once

#include "tpdm/adjacency.hpp"
#include "tpdm/compare.hpp"
#include "tpdm/components.hpp"
#include "tpdm/curvature_tensor.hpp"
#include "tpdm/distance_map.hpp"
#include "tpdm/distortion.hpp"
#include "tpdm/error.hpp"
#include "tpdm/io.hpp"
#include "tpdm/matching.hpp"
#include "tpdm/mesh.hpp"
#include "tpdm/parallel.hpp"
#include "tpdm/pooling.hpp"
#include "tpdm/psychometric.hpp"
#include "tpdm/roughness.hpp"
#include "tpdm/statistics.hpp"
#include "tpdm/tensor_distance.hpp"
