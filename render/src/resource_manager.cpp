#include "herd/render/resource_manager.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <bit>
#include <cassert>
#include <cstdio>
#include <iterator>
#include <string>
#include <utility>

namespace herd::render {
namespace {

std::string describe(const TargetKey& key) {
  return std::to_string(key.width) + "x" + std::to_string(key.height) + " " +
         std::string(to_string(key.format)) + (key.mipmapped ? " mipmapped" : "");
}

std::string_view state_name(TargetState state) {
  switch (state) {
    case TargetState::none:
      return "none";
    case TargetState::intermediate:
      return "intermediate";
    case TargetState::assigned:
      return "assigned";
    case TargetState::idle:
      return "idle";
    case TargetState::free:
      return "free";
  }
  return "unknown";
}

std::string describe(TargetHandle handle) {
  return "target #" + std::to_string(handle.index()) + "/" + std::to_string(handle.generation());
}

std::string hex(GLenum value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%04X", value);
  return text;
}

bool held(TargetState state) { return state == TargetState::intermediate || state == TargetState::assigned; }

}  // namespace

std::string_view to_string(TextureFormat format) {
  switch (format) {
    case TextureFormat::rgba8:
      return "rgba8";
    case TextureFormat::rg8:
      return "rg8";
    case TextureFormat::r8:
      return "r8";
    case TextureFormat::rgba16f:
      return "rgba16f";
    case TextureFormat::rg16f:
      return "rg16f";
    case TextureFormat::r16f:
      return "r16f";
    case TextureFormat::rgba32f:
      return "rgba32f";
    case TextureFormat::r32f:
      return "r32f";
    case TextureFormat::bc1:
      return "bc1";
    case TextureFormat::bc7:
      return "bc7";
  }
  return "unknown";
}

bool block_compressed(TextureFormat format) {
  return format == TextureFormat::bc1 || format == TextureFormat::bc7;
}

std::size_t bytes_per_pixel(TextureFormat format) {
  switch (format) {
    case TextureFormat::rgba8:
      return 4;
    case TextureFormat::rg8:
      return 2;
    case TextureFormat::r8:
      return 1;
    case TextureFormat::rgba16f:
      return 8;
    case TextureFormat::rg16f:
      return 4;
    case TextureFormat::r16f:
      return 2;
    case TextureFormat::rgba32f:
      return 16;
    case TextureFormat::r32f:
      return 4;
    case TextureFormat::bc1:
    case TextureFormat::bc7:
      return 0;
  }
  return 0;
}

int channel_count(TextureFormat format) {
  switch (format) {
    case TextureFormat::rgba8:
    case TextureFormat::rgba16f:
    case TextureFormat::rgba32f:
    case TextureFormat::bc7:
      return 4;
    case TextureFormat::bc1:
      return 3;
    case TextureFormat::rg8:
    case TextureFormat::rg16f:
      return 2;
    case TextureFormat::r8:
    case TextureFormat::r16f:
    case TextureFormat::r32f:
      return 1;
  }
  return 0;
}

std::uint32_t gl_internal_format(TextureFormat format) {
  switch (format) {
    case TextureFormat::rgba8:
      return GL_RGBA8;
    case TextureFormat::rg8:
      return GL_RG8;
    case TextureFormat::r8:
      return GL_R8;
    case TextureFormat::rgba16f:
      return GL_RGBA16F;
    case TextureFormat::rg16f:
      return GL_RG16F;
    case TextureFormat::r16f:
      return GL_R16F;
    case TextureFormat::rgba32f:
      return GL_RGBA32F;
    case TextureFormat::r32f:
      return GL_R32F;
    case TextureFormat::bc1:
      return GL_COMPRESSED_RGB_S3TC_DXT1_EXT;
    case TextureFormat::bc7:
      return GL_COMPRESSED_RGBA_BPTC_UNORM;
  }
  return GL_RGBA8;
}

int mip_levels(const TargetKey& key) {
  if (!key.mipmapped || key.width <= 0 || key.height <= 0) return 1;
  const auto largest = static_cast<unsigned>(std::max(key.width, key.height));
  return std::bit_width(largest);  // floor(log2(largest)) + 1
}

std::size_t target_bytes(const TargetKey& key) {
  if (key.width <= 0 || key.height <= 0) return 0;
  std::size_t bytes = 0;
  const int levels = mip_levels(key);
  for (int level = 0; level < levels; ++level) {
    const auto w = static_cast<std::size_t>(std::max(1, key.width >> level));
    const auto h = static_cast<std::size_t>(std::max(1, key.height >> level));
    if (block_compressed(key.format)) {
      bytes += ((w + 3) / 4) * ((h + 3) / 4) * (key.format == TextureFormat::bc1 ? 8 : 16);
    } else {
      bytes += w * h * bytes_per_pixel(key.format);
    }
  }
  return bytes;
}

ResourceManager::ResourceManager(Clock& clock, Logger& logger, const ResourceManagerConfig& config)
    : clock_(clock), logger_(logger), config_(config) {
  if (config_.lifetime.count() <= 0) config_.lifetime = default_lifetime;
  if (config_.free_stack_capacity == 0) config_.free_stack_capacity = default_free_stack_capacity;
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  max_texture_size_ = max_size;
}

ResourceManager::~ResourceManager() {
  report_leaks();
  for (std::uint32_t index = 0; index < slots_.size(); ++index) {
    if (slots_[index].state != TargetState::none) destroy(index);
  }
}

Result<TargetHandle> ResourceManager::acquire(const TargetKey& key) { return acquire_as(key, 0); }

Result<TargetHandle> ResourceManager::acquire(const TargetKey& key, OwnerId owner) {
  assert(owner != 0 &&
         "ResourceManager::acquire: owner 0 means nobody; use acquire(key) for an intermediate");
  return acquire_as(key, owner);
}

Result<TargetHandle> ResourceManager::acquire_as(const TargetKey& key, OwnerId owner) {
  if (key.width <= 0 || key.height <= 0) {
    return Error{"resource manager: target " + describe(key) + ": width and height must be positive"};
  }
  if (key.width > max_texture_size_ || key.height > max_texture_size_) {
    return Error{"resource manager: target " + describe(key) + ": larger than GL_MAX_TEXTURE_SIZE (" +
                 std::to_string(max_texture_size_) + ")"};
  }
  update();
  const std::uint32_t counted = key_index(key);

  std::uint32_t index = 0;
  bool found = false;
  // The youngest idle target first: it is the most likely to be hot in caches.
  for (auto it = idle_.rbegin(); it != idle_.rend(); ++it) {
    if (slots_[*it].target.key == key) {
      index = *it;
      idle_.erase(std::next(it).base());
      found = true;
      break;
    }
  }
  if (!found) {
    for (auto it = free_stack_.rbegin(); it != free_stack_.rend(); ++it) {
      if (slots_[*it].target.key == key) {
        index = *it;
        free_stack_.erase(std::next(it).base());
        found = true;
        ++stats_.stack_hits;
        break;
      }
    }
  }
  if (found) {
    ++stats_.hits;
    ++stats_.keys[counted].hits;
    Slot& slot = slots_[index];
    leave(slot);
    // Passes may have changed sampling state; a reused target starts like a new one.
    const GLuint texture = slot.texture.id();
    glTextureParameteri(texture, GL_TEXTURE_MIN_FILTER, key.mipmapped ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    glTextureParameteri(texture, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(texture, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(texture, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTextureParameteri(texture, GL_TEXTURE_BASE_LEVEL, 0);
    glTextureParameteri(texture, GL_TEXTURE_MAX_LEVEL, mip_levels(key) - 1);
  } else {
    if (!empty_slots_.empty()) {
      index = empty_slots_.back();
      empty_slots_.pop_back();
    } else {
      index = static_cast<std::uint32_t>(slots_.size());
      slots_.emplace_back();
    }
    if (Status allocated = allocate(slots_[index], key); !allocated) {
      empty_slots_.push_back(index);
      return allocated.error();
    }
    ++stats_.misses;
    slots_[index].key_index = counted;
    ++stats_.keys[counted].misses;
    ++stats_.keys[counted].live;
  }
  Slot& slot = slots_[index];
  slot.owner = owner;
  enter(slot, owner != 0 ? TargetState::assigned : TargetState::intermediate);
  return handle_of(index);
}

Status ResourceManager::allocate(Slot& slot, const TargetKey& key) {
  // Drain older errors so that the check below sees only this allocation's.
  while (glGetError() != GL_NO_ERROR) {
  }
  gl::Texture texture = gl::create_texture(GL_TEXTURE_2D);
  const int levels = mip_levels(key);
  glTextureStorage2D(texture.id(), levels, gl_internal_format(key.format), key.width, key.height);
  glTextureParameteri(texture.id(), GL_TEXTURE_MIN_FILTER,
                      key.mipmapped ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
  glTextureParameteri(texture.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  // A compressed coat cannot be drawn into: it has no framebuffer.
  gl::Framebuffer framebuffer;
  if (!block_compressed(key.format)) {
    framebuffer = gl::create_framebuffer();
    glNamedFramebufferTexture(framebuffer.id(), GL_COLOR_ATTACHMENT0, texture.id(), 0);
  }
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) {
    return Error{"resource manager: target " + describe(key) + ": allocation failed (GL error " + hex(error) +
                 (error == GL_OUT_OF_MEMORY ? ", out of memory)" : ")")};
  }
  if (framebuffer) {
    const GLenum status = glCheckNamedFramebufferStatus(framebuffer.id(), GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      return Error{"resource manager: target " + describe(key) + ": framebuffer incomplete (status " +
                   hex(status) + ")"};
    }
    ++stats_.live_framebuffers;
  }
  slot.target = RenderTarget{texture.id(), framebuffer.id(), key};
  slot.texture = std::move(texture);
  slot.framebuffer = std::move(framebuffer);
  ++stats_.live_textures;
  stats_.live_bytes += target_bytes(key);
  return Ok{};
}

bool ResourceManager::assign(TargetHandle handle, OwnerId owner) {
  assert(owner != 0 && "ResourceManager::assign: owner 0 means nobody; use unassign()");
  Slot* slot = lookup(handle);
  if (slot == nullptr) {
    logger_.log(LogLevel::warning, "resource manager: assign: " + describe(handle) + " is stale; ignored");
    return false;
  }
  leave(*slot);
  slot->owner = owner;
  enter(*slot, TargetState::assigned);
  return true;
}

bool ResourceManager::unassign(TargetHandle handle) {
  Slot* slot = lookup(handle);
  if (slot == nullptr) {
    logger_.log(LogLevel::warning, "resource manager: unassign: " + describe(handle) + " is stale; ignored");
    return false;
  }
  leave(*slot);
  slot->owner = 0;
  enter(*slot, TargetState::intermediate);
  return true;
}

bool ResourceManager::release(TargetHandle handle) {
  Slot* slot = lookup(handle);
  if (slot == nullptr) {
    logger_.log(LogLevel::warning, "resource manager: release: " + describe(handle) + " is stale; ignored");
    return false;
  }
  leave(*slot);
  slot->owner = 0;
  slot->released_at = clock_.now();
  if (++slot->generation == 0) slot->generation = 1;  // the held handle goes stale
  enter(*slot, TargetState::idle);
  idle_.push_back(handle.index());
  return true;
}

std::size_t ResourceManager::release_owner(OwnerId owner) {
  if (owner == 0) return 0;
  std::size_t released = 0;
  for (std::uint32_t index = 0; index < slots_.size(); ++index) {
    const Slot& slot = slots_[index];
    if (slot.state == TargetState::assigned && slot.owner == owner) {
      release(handle_of(index));
      ++released;
    }
  }
  return released;
}

const RenderTarget* ResourceManager::get(TargetHandle handle) const {
  const Slot* slot = lookup(handle);
  return slot != nullptr ? &slot->target : nullptr;
}

TargetState ResourceManager::state(TargetHandle handle) const {
  const Slot* slot = lookup(handle);
  return slot != nullptr ? slot->state : TargetState::none;
}

OwnerId ResourceManager::owner(TargetHandle handle) const {
  const Slot* slot = lookup(handle);
  return slot != nullptr ? slot->owner : 0;
}

std::size_t ResourceManager::update() {
  if (idle_.empty()) return 0;
  const Microseconds now = clock_.now();
  std::size_t expired = 0;
  // idle_ is in release order and the clock is monotonic, so expired targets form a prefix.
  while (expired < idle_.size() && now - slots_[idle_[expired]].released_at >= config_.lifetime) ++expired;
  for (std::size_t i = 0; i < expired; ++i) {
    const std::uint32_t index = idle_[i];
    Slot& slot = slots_[index];
    ++stats_.expired;
    ++stats_.keys[slot.key_index].expired;
    if (free_stack_.size() == config_.free_stack_capacity) {
      const auto at = free_stack_.begin() + static_cast<std::ptrdiff_t>(eviction_victim(slot.key_index));
      const std::uint32_t victim = *at;
      free_stack_.erase(at);
      ++stats_.evicted;
      ++stats_.keys[slots_[victim].key_index].evicted;
      destroy(victim);
    }
    leave(slot);
    enter(slot, TargetState::free);
    free_stack_.push_back(index);
  }
  idle_.erase(idle_.begin(), idle_.begin() + static_cast<std::ptrdiff_t>(expired));
  return expired;
}

std::size_t ResourceManager::eviction_victim(std::uint32_t incoming) {
  // A key's second copy only serves a second target of that key held at once; its only copy
  // serves any later acquire of it. So a full stack gives up a duplicate first (the copy that has
  // waited longest), and only when every key on it is unique its bottom, the target that has
  // waited longest: what expired last is what the current work last used.
  stack_key_counts_.assign(stats_.keys.size(), 0);
  for (std::uint32_t index : free_stack_) ++stack_key_counts_[slots_[index].key_index];
  ++stack_key_counts_[incoming];
  for (std::size_t at = 0; at < free_stack_.size(); ++at) {
    if (stack_key_counts_[slots_[free_stack_[at]].key_index] > 1) return at;
  }
  return 0;
}

std::size_t ResourceManager::trim() {
  const std::size_t count = idle_.size() + free_stack_.size();
  for (std::uint32_t index : idle_) destroy(index);
  for (std::uint32_t index : free_stack_) destroy(index);
  idle_.clear();
  free_stack_.clear();
  return count;
}

std::uint32_t ResourceManager::key_index(const TargetKey& key) {
  // A handful of keys in any real use: a linear search beats hashing.
  for (std::uint32_t i = 0; i < stats_.keys.size(); ++i) {
    if (stats_.keys[i].key == key) return i;
  }
  stats_.keys.push_back(KeyStats{key});
  return static_cast<std::uint32_t>(stats_.keys.size() - 1);
}

std::vector<TargetHandle> ResourceManager::held() const {
  std::vector<TargetHandle> handles;
  for (std::uint32_t index = 0; index < slots_.size(); ++index) {
    if (render::held(slots_[index].state)) handles.push_back(handle_of(index));
  }
  return handles;
}

std::size_t ResourceManager::report_leaks() const {
  const std::vector<TargetHandle> leaks = held();
  for (TargetHandle handle : leaks) {
    const Slot& slot = slots_[handle.index()];
    std::string text = "resource manager: leak: " + describe(handle) + " (" + describe(slot.target.key) +
                       ", " + std::string(state_name(slot.state));
    if (slot.owner != 0) text += ", owner " + std::to_string(slot.owner);
    logger_.log(LogLevel::warning, text + ") was never released");
  }
  return leaks.size();
}

ResourceManager::Slot* ResourceManager::lookup(TargetHandle handle) {
  return const_cast<Slot*>(std::as_const(*this).lookup(handle));
}

const ResourceManager::Slot* ResourceManager::lookup(TargetHandle handle) const {
  if (!handle || handle.index() >= slots_.size()) return nullptr;
  const Slot& slot = slots_[handle.index()];
  if (slot.generation != handle.generation() || !render::held(slot.state)) return nullptr;
  return &slot;
}

TargetHandle ResourceManager::handle_of(std::uint32_t index) const {
  return TargetHandle{(static_cast<std::uint64_t>(slots_[index].generation) << 32) | index};
}

CategoryStats& ResourceManager::category(TargetState state) {
  switch (state) {
    case TargetState::assigned:
      return stats_.assigned;
    case TargetState::intermediate:
      return stats_.intermediate;
    case TargetState::idle:
      return stats_.idle;
    case TargetState::free:
    case TargetState::none:
      break;
  }
  return stats_.free_stack;
}

void ResourceManager::enter(Slot& slot, TargetState state) {
  assert(slot.state == TargetState::none && "ResourceManager: a slot enters a state only after leaving one");
  slot.state = state;
  CategoryStats& counts = category(state);
  ++counts.targets;
  counts.bytes += target_bytes(slot.target.key);
}

void ResourceManager::leave(Slot& slot) {
  assert(slot.state != TargetState::none && "ResourceManager: leaving no state");
  CategoryStats& counts = category(slot.state);
  --counts.targets;
  counts.bytes -= target_bytes(slot.target.key);
  slot.state = TargetState::none;
}

void ResourceManager::destroy(std::uint32_t index) {
  Slot& slot = slots_[index];
  leave(slot);
  if (slot.framebuffer) --stats_.live_framebuffers;
  slot.texture.reset();
  slot.framebuffer.reset();
  --stats_.live_textures;
  stats_.live_bytes -= target_bytes(slot.target.key);
  ++stats_.deleted;
  ++stats_.keys[slot.key_index].deleted;
  --stats_.keys[slot.key_index].live;
  slot.target = RenderTarget{};
  slot.owner = 0;
  if (++slot.generation == 0) slot.generation = 1;
  empty_slots_.push_back(index);
}

}  // namespace herd::render
