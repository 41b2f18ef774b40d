// Huge pages for the large arrays of million-vertex meshes. Debian's kernels
// give transparent huge pages only to memory that asks for them (madvise);
// glibc's malloc asks when GLIBC_TUNABLES holds glibc.malloc.hugetlb=1,
// which it reads at start-up only. On a virtual machine the page faults of
// fresh memory, one per 4 KiB, cost seconds on million-vertex meshes (the 1M
// compare: 11.9 s with 4 KiB pages, 8.3 s with huge pages; docs/choices.md).
#pragma once

namespace tpdm {

// Call first in main(). Unless GLIBC_TUNABLES already names
// glibc.malloc.hugetlb and OMP_WAIT_POLICY is set, or TPDM_NO_HUGE_PAGES is
// set, restarts the program once (execv of /proc/self/exe, same arguments)
// with what is missing added: glibc.malloc.hugetlb=1, and
// OMP_WAIT_POLICY=passive (idle threads sleep rather than spin; on the
// development VM the 1M compare took 4.21 s instead of 4.51 s, mean of 6
// interleaved runs, with less system time). Returns normally when it does
// not restart (not Linux, exec refused, nothing to add).
void restart_with_huge_pages(char** argv);

}  // namespace tpdm
