#include "memory_check.hpp"

#include <sys/resource.h>

#include <cstdio>
#include <cstring>
#include <limits>

#include "tpdm/error.hpp"

namespace tpdm::detail {

namespace {

// A "Key:   value kB" line of a /proc file, in bytes; `fallback` if absent.
std::size_t proc_value(const char* file, const char* key, std::size_t fallback) {
  std::FILE* f = std::fopen(file, "r");
  if (!f) return fallback;
  char line[256];
  std::size_t value = fallback;
  const std::size_t n = std::strlen(key);
  while (std::fgets(line, sizeof line, f)) {
    if (std::strncmp(line, key, n) != 0) continue;
    unsigned long long kb = 0;
    if (std::sscanf(line + n, " %llu", &kb) == 1) value = static_cast<std::size_t>(kb) * 1024;
    break;
  }
  std::fclose(f);
  return value;
}

}  // namespace

std::size_t available_memory() {
  constexpr std::size_t kUnknown = std::numeric_limits<std::size_t>::max();
  std::size_t available = proc_value("/proc/meminfo", "MemAvailable:", kUnknown);
  rlimit limit{};
  if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    const std::size_t mapped = proc_value("/proc/self/status", "VmSize:", 0);
    const std::size_t cap = static_cast<std::size_t>(limit.rlim_cur);
    available = std::min(available, cap > mapped ? cap - mapped : 0);
  }
  return available;
}

void require_memory(std::size_t bytes, const std::string& name, const char* what) {
  const std::size_t available = available_memory();
  if (bytes <= available) return;
  char text[160];
  std::snprintf(text, sizeof text, "not enough memory for %s: about %.3g GB needed, %.3g GB available", what,
                static_cast<double>(bytes) / 1e9, static_cast<double>(available) / 1e9);
  throw Error(ErrorCode::insufficient_memory, name + ": " + text);
}

}  // namespace tpdm::detail
