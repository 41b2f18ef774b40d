// A count and its noun for messages: "1 vertex", "2 vertices".
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace tpdm::detail {

inline std::string counted(std::size_t n, std::string_view one, std::string_view many) {
  return std::to_string(n) + ' ' + std::string(n == 1 ? one : many);
}

}  // namespace tpdm::detail
