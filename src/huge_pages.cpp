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
  const char* current = std::getenv("GLIBC_TUNABLES");
  if (current && std::strstr(current, "glibc.malloc.hugetlb")) return;
  std::string value = current && *current ? std::string(current) + ":" : std::string();
  value += "glibc.malloc.hugetlb=1";
  if (::setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  ::execv("/proc/self/exe", argv);
  // Not restarted: go on with ordinary pages, and do not try again in children.
  ::setenv("TPDM_NO_HUGE_PAGES", "1", 1);
#else
  (void)argv;
#endif
}

}  // namespace tpdm
