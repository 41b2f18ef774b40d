// Memory known to be needed, checked before it is allocated: a clear error
// rather than the kernel's out-of-memory killer.
#pragma once

#include <cstddef>
#include <string>

namespace tpdm::detail {

// What this process can still allocate: the kernel's MemAvailable, or the
// address-space limit (RLIMIT_AS) less what is mapped, whichever is smaller.
std::size_t available_memory();

// Throws tpdm::Error (insufficient_memory) naming `name` when `bytes` are
// more than available_memory().
void require_memory(std::size_t bytes, const std::string& name, const char* what);

}  // namespace tpdm::detail
