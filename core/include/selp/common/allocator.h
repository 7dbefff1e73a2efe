/// @file
/// Process-wide allocator settings for programs that build large automata.
#pragma once

#include <cstddef>

namespace selp {

/// Keeps freed memory in the process instead of handing it back to the
/// operating system at once (glibc: allocations up to 32 MiB come from the
/// heap, which grows in 64 MiB steps and is trimmed only past 512 MiB
/// free). An automaton of
/// 10^5 states allocates and frees tens of MiB per build; touching fresh
/// pages for every request cost about as much as the build itself (tabletop
/// scale, bench/ltl_bench.cc). Call once at the start of main(); a no-op on
/// other C libraries.
void RetainFreedMemory();

/// Hands freed heap memory back to the operating system when more than
/// `threshold_bytes` of it is held, so that the resident size comes down
/// after a peak. Cheap to call after every large request: it checks at most
/// once per second. A no-op on other C libraries.
void TrimFreedMemoryAbove(std::size_t threshold_bytes);

}  // namespace selp
