#pragma once
/// \file How FuseLab's heap gets its memory from the kernel.

namespace fuselab {

/// Asks for the heap to be backed by transparent huge pages (2 MB) where the kernel gives them only
/// on request (/sys/kernel/mm/transparent_hugepage/enabled = madvise, Debian's default): one page
/// fault then maps 2 MB instead of 4 KB. libsdformat allocates about 50 MB of small objects to parse
/// a world (12 k page faults with 4 KB pages), and a page fault costs 5-13 µs on a virtual machine
/// such as the one docs/performance.md measures on.
///
/// Reserves 512 MB of address space at the top of the heap (no memory is used until touched), marks
/// it for huge pages, keeps allocations up to 32 MB on the heap rather than in their own mappings,
/// and stops malloc from giving the top of the heap back to the kernel on every free (malloc_trim
/// still does). Call it first thing in main, before threads exist. Does nothing where malloc is not
/// glibc's on the program break (sanitizer or valgrind builds) and where madvise refuses. Changes
/// no result: only where memory comes from.
void use_huge_pages_for_heap() noexcept;

/// True when the address is in a mapping the kernel may back with huge pages (VmFlags "hg" in
/// /proc/self/smaps), for tests.
bool in_huge_page_mapping(const void* address);

}  // namespace fuselab
