#include "process_memory.hpp"

#include <unistd.h>

#include <fstream>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

// glibc's allocator is the one in use: not under AddressSanitizer, which brings its own (its
// mallopt does nothing and glibc's figures would describe a heap nobody allocates from).
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define HERD_GLIBC_MALLOC 1
#else
#define HERD_GLIBC_MALLOC 0
#endif

namespace herd::scenes {

std::uint64_t resident_set_bytes() {
  // statm: size resident shared text lib data dt, in pages.
  std::ifstream statm("/proc/self/statm");
  std::uint64_t size = 0;
  std::uint64_t resident = 0;
  if (!(statm >> size >> resident)) return 0;
  const long page = sysconf(_SC_PAGESIZE);
  return resident * static_cast<std::uint64_t>(page > 0 ? page : 4096);
}

AllocatorSettings tune_allocator() {
#if HERD_GLIBC_MALLOC
  constexpr int mmap_threshold = 256 * 1024;
  constexpr int trim_threshold = 64 * 1024 * 1024;
  if (mallopt(M_MMAP_THRESHOLD, mmap_threshold) == 1 && mallopt(M_TRIM_THRESHOLD, trim_threshold) == 1) {
    return {true, mmap_threshold, trim_threshold, 10.0};
  }
#endif
  return {};
}

void release_free_heap() {
#if HERD_GLIBC_MALLOC
  malloc_trim(0);
#endif
}

std::optional<HeapFigures> heap_figures() {
#if HERD_GLIBC_MALLOC && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
  const struct mallinfo2 info = mallinfo2();
  return HeapFigures{info.uordblks, info.fordblks, info.hblkhd};
#else
  return std::nullopt;
#endif
}

}  // namespace herd::scenes
