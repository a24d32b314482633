#include "core/memory.h"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace fuselab {

void use_huge_pages_for_heap() noexcept {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  constexpr std::size_t kReserve = std::size_t{512} << 20;
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // also turns off glibc's sliding threshold
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // Grow the heap once by the reserve: the next allocation that needs more heap asks for it.
  const auto brk0 = reinterpret_cast<std::uintptr_t>(sbrk(0));
  mallopt(M_TOP_PAD, static_cast<int>(kReserve));
  // The probe must not fit in what the heap has free at its top, or the heap would not grow.
  const std::size_t probe_size = mallinfo2().keepcost + (std::size_t{1} << 20);
  void* probe = probe_size < (std::size_t{16} << 20) ? std::malloc(probe_size) : nullptr;
  mallopt(M_TOP_PAD, 128 << 10);  // glibc's default
  const auto brk1 = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const auto at = reinterpret_cast<std::uintptr_t>(probe);
  // On the break: the heap grew by the reserve, and the probe lies just below the new break (it
  // starts where the old top of the heap began, a little below the old break).
  if (probe != nullptr && brk1 >= brk0 + kReserve && at + probe_size <= brk1 && brk1 - at <= kReserve + 2 * probe_size) {
    const std::uintptr_t begin = (at + kHuge - 1) & ~(kHuge - 1), end = brk1 & ~(kHuge - 1);
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }
  std::free(probe);
}

bool in_huge_page_mapping(const void* address) {
  const auto a = reinterpret_cast<std::uintptr_t>(address);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    const auto dash = line.find('-');
    if (dash != std::string::npos && dash < 17 && line.find(' ') > dash) {
      const std::uintptr_t lo = std::stoull(line.substr(0, dash), nullptr, 16);
      const std::uintptr_t hi = std::stoull(line.substr(dash + 1, line.find(' ') - dash - 1), nullptr, 16);
      inside = a >= lo && a < hi;
    } else if (inside && line.rfind("VmFlags:", 0) == 0) {
      std::istringstream flags(line.substr(8));
      std::string f;
      while (flags >> f)
        if (f == "hg") return true;
      return false;
    }
  }
  return false;
}

}  // namespace fuselab
