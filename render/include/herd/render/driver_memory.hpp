#pragma once
// The driver's own figure for video memory, where it offers one: GL_NVX_gpu_memory_info (NVIDIA)
// or GL_ATI_meminfo (AMD). Queried only when the current context lists the extension; Mesa's
// llvmpipe offers neither. Needs a current GL context.

#include <cstdint>
#include <optional>
#include <string_view>

namespace herd::render {

/// Which extension a figure came from.
enum class DriverMemorySource : std::uint8_t { nvx_gpu_memory_info, ati_meminfo };

/// What the driver says, in bytes.
struct DriverMemory {
  DriverMemorySource source = DriverMemorySource::nvx_gpu_memory_info;
  std::uint64_t free_bytes = 0;  ///< NVX: CURRENT_AVAILABLE_VIDMEM; ATI: TEXTURE_FREE_MEMORY (total free)
  std::optional<std::uint64_t> total_bytes;    ///< NVX: TOTAL_AVAILABLE_MEMORY; ATI gives none
  std::optional<std::uint64_t> evicted_bytes;  ///< NVX: EVICTED_MEMORY so far
};

/// Whether the current context lists the GL extension `name` (GL_NUM_EXTENSIONS / glGetStringi).
[[nodiscard]] bool has_gl_extension(std::string_view name);

/// The driver's memory figure, or nullopt when neither extension is listed.
[[nodiscard]] std::optional<DriverMemory> query_driver_memory();

}  // namespace herd::render
