// Internal: the PLY writer shared by write_mesh and the distance map.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "tpdm/mesh.hpp"

namespace tpdm::detail {

struct PlyVertexExtras {
  const std::vector<float>* quality = nullptr;
  const std::vector<std::array<std::uint8_t, 3>>* colours = nullptr;
  bool float_coordinates = false;  // float x, y, z (the most widely read) instead of double
};

std::string encode_ply(const Mesh& mesh, bool binary, const PlyVertexExtras& extras = {});

}  // namespace tpdm::detail
