#include "herd/render/driver_memory.hpp"

#include <epoxy/gl.h>

namespace herd::render {

namespace {
// Both extensions report kibibytes.
constexpr std::uint64_t kib = 1024;
}  // namespace

bool has_gl_extension(std::string_view name) {
  GLint count = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &count);
  for (GLint i = 0; i < count; ++i) {
    const auto* extension =
        reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)));
    if (extension != nullptr && name == extension) return true;
  }
  return false;
}

std::optional<DriverMemory> query_driver_memory() {
  if (has_gl_extension("GL_NVX_gpu_memory_info")) {
    GLint total = 0;
    GLint available = 0;
    GLint evicted = 0;
    glGetIntegerv(GL_GPU_MEMORY_INFO_TOTAL_AVAILABLE_MEMORY_NVX, &total);
    glGetIntegerv(GL_GPU_MEMORY_INFO_CURRENT_AVAILABLE_VIDMEM_NVX, &available);
    glGetIntegerv(GL_GPU_MEMORY_INFO_EVICTED_MEMORY_NVX, &evicted);
    DriverMemory memory;
    memory.source = DriverMemorySource::nvx_gpu_memory_info;
    memory.free_bytes = static_cast<std::uint64_t>(available) * kib;
    memory.total_bytes = static_cast<std::uint64_t>(total) * kib;
    memory.evicted_bytes = static_cast<std::uint64_t>(evicted) * kib;
    return memory;
  }
  if (has_gl_extension("GL_ATI_meminfo")) {
    // Four values: total free, largest free block, total auxiliary free, largest auxiliary block.
    GLint values[4] = {};
    glGetIntegerv(GL_TEXTURE_FREE_MEMORY_ATI, values);
    DriverMemory memory;
    memory.source = DriverMemorySource::ati_meminfo;
    memory.free_bytes = static_cast<std::uint64_t>(values[0]) * kib;
    return memory;
  }
  return std::nullopt;
}

}  // namespace herd::render
