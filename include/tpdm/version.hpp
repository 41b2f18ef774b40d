// The version of tpdm: the command's --version and the "version" field of every JSON.
#pragma once

#include <string_view>

namespace tpdm {

std::string_view version();  // "0.2.0"

}  // namespace tpdm
