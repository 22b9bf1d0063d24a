#pragma once
// What the soak reads of this process's memory and how it sets the C library's allocator up:
// the resident set, the heap's own figures, and the fixed mmap threshold that keeps texture
// storage out of the heap (see tune_allocator()).

#include <cstdint>
#include <optional>

namespace herd::scenes {

/// This process's resident set in bytes (from /proc/self/statm); 0 when it cannot be read.
[[nodiscard]] std::uint64_t resident_set_bytes();

/// The C library's heap, summed over its arenas.
struct HeapFigures {
  std::uint64_t in_use_bytes = 0;   ///< allocated from the heap (not counting own-mmap blocks)
  std::uint64_t free_bytes = 0;     ///< free chunks inside the heap: memory kept, not given back
  std::uint64_t mmapped_bytes = 0;  ///< blocks the allocator mapped on their own (freed = unmapped)
};
/// The heap's figures (glibc's mallinfo2); none with another allocator (or under AddressSanitizer).
[[nodiscard]] std::optional<HeapFigures> heap_figures();

/// The C library allocator's settings a soak runs under (see tune_allocator()).
struct AllocatorSettings {
  bool tuned = false;                ///< false: the C library's defaults (or no glibc)
  std::uint64_t mmap_threshold = 0;  ///< blocks of at least this get their own mapping (tuned only)
  std::uint64_t trim_threshold = 0;  ///< free heap top kept before it is given back (tuned only)
  /// Seconds between release_free_heap() calls during a run (tuned only; 0: never).
  double release_interval = 0.0;
};
/// The soak's allocator settings for this process (glibc's allocator only; else untuned): a fixed
/// mmap threshold of 256 KiB and a trim threshold of 64 MiB. Why: glibc raises its mmap threshold
/// to the size of every mmapped block freed (up to 32 MiB), so after the first render target is
/// deleted, llvmpipe's texture storage (5.6 MB per 1024² coat) comes from the heap, between the
/// driver's transient scene memory; freed there it is not given back, and the resident set creeps
/// up and swings with variations on. With a fixed threshold a block from 256 KiB up that the heap
/// has no free room for gets its own mapping, returned when freed (one the heap has room for still
/// comes from the heap). Fixing it also stops glibc's dynamic trim threshold; 64 MiB is where that
/// rule ends (twice its largest mmap threshold), so the heap keeps its working set as glibc would.
/// Call once, before the soak allocates. Any process can do the same (mallopt or GLIBC_TUNABLES).
/// The settings also ask for release_free_heap() every 10 s: see there.
AllocatorSettings tune_allocator();

/// Gives the pages of the heap's free chunks back to the system (glibc's malloc_trim(0)); nothing
/// with another allocator. Why: the heap's live bytes stay flat over a soak (±1 MB), but its free
/// chunks drift up, about 0.5 MB a minute with variations on: the driver's and the passes'
/// transient blocks under the mmap threshold land at new places between long-lived ones, and the
/// free space they leave stays resident. Released every few seconds, the resident set follows the
/// live heap instead of its high-water mark. Cheap (a walk of the free lists).
void release_free_heap();

}  // namespace herd::scenes
