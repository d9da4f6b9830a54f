#pragma once
// Allocator settings for programs that compute many large results in a row (the CLI, the server,
// the MPI study, the benchmarks). A 30 s time-domain response allocates some 10 MB of series and
// spectra; glibc maps blocks above 128 KB freshly and unmaps them on free, so every evaluation
// pays a page fault per 4 KB page touched (measured: 103 -> 64 ms for the 30 s response on the
// virtualised 2-core machine). Keeping blocks up to 32 MiB in the heap, and the heap untrimmed,
// lets the next evaluation reuse the pages. The cost: freed memory stays with the process, up
// to its peak working set.

namespace wheelset {

/// glibc: M_MMAP_THRESHOLD 32 MiB (its maximum) and M_TRIM_THRESHOLD 512 MiB; elsewhere
/// nothing. Call once at start-up, before threads start.
void tuneAllocatorForLargeResults();

}  // namespace wheelset
