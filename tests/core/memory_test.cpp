// The heap on huge pages: after use_huge_pages_for_heap, new heap blocks lie in a mapping marked for
// transparent huge pages, and memory still works as memory.
#include "core/memory.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace fuselab {
namespace {

bool sanitized() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return true;
#else
  return false;
#endif
}

std::string thp_mode() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string s;
  std::getline(f, s);
  return s;
}

TEST(Memory, HeapBlocksLieInAHugePageMappingAfterwards) {
  if (sanitized()) GTEST_SKIP() << "the sanitizer's allocator does not use the program break";
  if (thp_mode().empty() || thp_mode().find("[never]") != std::string::npos)
    GTEST_SKIP() << "this kernel offers no transparent huge pages: '" << thp_mode() << "'";
  use_huge_pages_for_heap();
  // a block made after the call, larger than anything free: it comes from the top of the heap, and
  // stays on the heap (below the 32 MB mmap threshold; glibc's own threshold starts at 128 KB)
  std::vector<std::unique_ptr<char[]>> blocks;
  blocks.emplace_back(new char[8 << 20]);
  // (the heap's first 2 MB boundary after the call may fall inside the block: look at its middle)
  EXPECT_TRUE(in_huge_page_mapping(blocks.back().get() + (4 << 20)));
  // and they are ordinary memory
  std::memset(blocks.back().get(), 0x5a, 8 << 20);
  EXPECT_EQ(blocks.back()[(8 << 20) - 1], 0x5a);
}

TEST(Memory, AStackAddressIsNotInAHugePageMapping) {
  int on_stack = 0;
  EXPECT_FALSE(in_huge_page_mapping(&on_stack));  // the check can say no
}

}  // namespace
}  // namespace fuselab
