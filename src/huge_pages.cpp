#include "tpdm/huge_pages.hpp"

#include <cstdlib>
#include <cstring>
#include <string>

#if defined(__linux__)
#include <unistd.h>
#endif

namespace tpdm {

void restart_with_huge_pages(char** argv) {
#if defined(__linux__)
  if (std::getenv("TPDM_NO_HUGE_PAGES")) return;
  bool changed = false;
  const char* current = std::getenv("GLIBC_TUNABLES");
  if (!(current && std::strstr(current, "glibc.malloc.hugetlb"))) {
    std::string value = current && *current ? std::string(current) + ":" : std::string();
    value += "glibc.malloc.hugetlb=1";
    if (::setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
    changed = true;
  }
  // Idle OpenMP threads sleep instead of spinning (read when libgomp loads).
  if (!std::getenv("OMP_WAIT_POLICY")) changed |= ::setenv("OMP_WAIT_POLICY", "passive", 1) == 0;
  if (!changed) return;
  ::execv("/proc/self/exe", argv);
  // Not restarted: go on as we are, and do not try again in children.
  ::setenv("TPDM_NO_HUGE_PAGES", "1", 1);
#else
  (void)argv;
#endif
}

}  // namespace tpdm
