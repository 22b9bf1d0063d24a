#pragma once
// The resource manager (seed 4.2.2): every render target (a texture and a framebuffer with it as
// colour attachment 0) comes from here, keyed by size and format, named by a generational handle.
//
// State machine of a target:
//   (new) --acquire, miss--> intermediate | assigned
//   intermediate --assign(owner)--> assigned          assigned --assign(other)--> assigned
//   intermediate | assigned --release--> idle         (handle goes stale, release time stamped)
//   idle --acquire of the same key--> intermediate | assigned     (a hit; youngest idle first)
//   idle --update(), idle for >= lifetime (500 ms)--> free stack (top); a full stack first
//       deletes one target: the lowest (longest-waiting) one whose key has another copy on the
//       stack or is the key coming in, else, every key on it being unique, its bottom target
//   free stack --acquire of the same key--> intermediate | assigned (a hit; topmost match first)
//   idle | free stack --trim()--> deleted              everything --~ResourceManager--> deleted
// acquire() looks at idle targets, then the free stack, and allocates only when neither has the
// key (a miss). Held targets (intermediate or assigned) never expire; they are the caller's until
// released. acquire() runs update() first, so expiry also happens without explicit update calls.
// Handles are index + generation; the generation changes whenever a target is released or
// deleted, so a stale handle looks up as null, and the zero handle is never valid.
// Needs a current GL 4.5 context for its whole life, on one thread.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string_view>
#include <vector>

#include "herd/anim/result.hpp"
#include "herd/render/clock.hpp"
#include "herd/render/gl.hpp"
#include "herd/render/log.hpp"

namespace herd::render {

/// Pixel formats of render targets: colour-renderable in GL 4.5 core, and the two block-compressed
/// formats of finished coats (BC1: GL_COMPRESSED_RGB_S3TC_DXT1_EXT, BC7: GL_COMPRESSED_RGBA_BPTC_UNORM),
/// which are written by copies and uploads and have no framebuffer.
enum class TextureFormat : std::uint8_t { rgba8, rg8, r8, rgba16f, rg16f, r16f, rgba32f, r32f, bc1, bc7 };

/// "rgba8", "r16f", ...
[[nodiscard]] std::string_view to_string(TextureFormat format);
/// Whether `format` is block-compressed (4 × 4 texels a block: bc1, bc7).
[[nodiscard]] bool block_compressed(TextureFormat format);
/// Bytes per texel; 0 for a block-compressed format (target_bytes() counts its blocks).
[[nodiscard]] std::size_t bytes_per_pixel(TextureFormat format);
/// Channels per texel (1, 2 or 4).
[[nodiscard]] int channel_count(TextureFormat format);
/// The GL sized internal format (GL_RGBA8, GL_R16F, ...).
[[nodiscard]] std::uint32_t gl_internal_format(TextureFormat format);

/// What a render target is: size, format, with or without a full mip chain.
struct TargetKey {
  int width = 0;
  int height = 0;
  TextureFormat format = TextureFormat::rgba8;
  bool mipmapped =
      false;  ///< full mip chain down to 1x1 (filled by the caller, e.g. glGenerateTextureMipmap)
  friend bool operator==(const TargetKey&, const TargetKey&) = default;
};

/// Number of mip levels of a key's texture (1 when not mipmapped).
[[nodiscard]] int mip_levels(const TargetKey& key);
/// GPU bytes of a key's texture, all levels.
[[nodiscard]] std::size_t target_bytes(const TargetKey& key);

/// Names a render target: slot index + generation; 0 is "no target".
struct TargetHandle {
  std::uint64_t id = 0;  ///< low 32 bits: slot index, high 32 bits: generation (never 0 when valid)
  [[nodiscard]] std::uint32_t index() const { return static_cast<std::uint32_t>(id); }
  [[nodiscard]] std::uint32_t generation() const { return static_cast<std::uint32_t>(id >> 32); }
  explicit operator bool() const { return id != 0; }
  friend bool operator==(TargetHandle, TargetHandle) = default;
};

/// Who a target is assigned to (e.g. an entity id); 0 is "nobody".
using OwnerId = std::uint64_t;

/// What a target is doing.
enum class TargetState : std::uint8_t { none, intermediate, assigned, idle, free };

/// A render target's GL names and key, as a lookup returns it.
struct RenderTarget {
  std::uint32_t texture = 0;      ///< GL_TEXTURE_2D, immutable storage of key's format and levels
  std::uint32_t framebuffer = 0;  ///< colour attachment 0 = texture level 0, complete (0 when compressed)
  TargetKey key;
};

/// Targets and bytes in one category.
struct CategoryStats {
  std::uint64_t targets = 0;
  std::uint64_t bytes = 0;
};

/// Counters of one key: which targets are asked for, which allocate, which churn.
struct KeyStats {
  TargetKey key;
  std::uint64_t hits = 0;     ///< acquires served by an idle or free-stack target
  std::uint64_t misses = 0;   ///< acquires that allocated a new target
  std::uint64_t expired = 0;  ///< idle targets that reached the lifetime (onto the free stack)
  std::uint64_t evicted = 0;  ///< targets deleted to make room on the full free stack
  std::uint64_t deleted = 0;  ///< all deletions (evicted, trimmed, at shutdown)
  std::uint64_t live = 0;     ///< targets of this key alive now, in any state
};

/// Counters, updated in place on every change (reading them costs nothing).
struct ResourceStats {
  CategoryStats assigned;               ///< held, assigned to an owner
  CategoryStats intermediate;           ///< held, transient
  CategoryStats idle;                   ///< released, waiting for expiry or reuse
  CategoryStats free_stack;             ///< expired, kept for reuse
  std::uint64_t live_textures = 0;      ///< GL textures alive (one per target)
  std::uint64_t live_framebuffers = 0;  ///< GL framebuffers alive (one per target)
  std::uint64_t live_bytes = 0;         ///< all four categories
  std::uint64_t hits = 0;               ///< acquires served by an idle or free-stack target
  std::uint64_t stack_hits = 0;         ///< of which from the free stack
  std::uint64_t misses = 0;             ///< acquires that allocated a new target
  std::uint64_t expired = 0;            ///< idle targets that reached the lifetime
  std::uint64_t deleted = 0;            ///< targets deleted (past the stack cap, trimmed, or at shutdown)
  std::uint64_t evicted = 0;            ///< of which to make room on the full free stack
  std::vector<KeyStats> keys;           ///< per key, in the order each key was first acquired
};

/// Settings; zero means the default.
struct ResourceManagerConfig {
  Microseconds lifetime{0};             ///< idle time before a target expires; 0 → 500 ms
  std::size_t free_stack_capacity = 0;  ///< targets kept on the free stack; 0 → 7
};

/// Owns every render target. Not copyable or movable (handles point into it).
class ResourceManager {
 public:
  static constexpr Microseconds default_lifetime{500'000};
  static constexpr std::size_t default_free_stack_capacity = 7;

  /// Needs the GL context current; `clock` and `logger` must outlive the manager.
  ResourceManager(Clock& clock, Logger& logger, const ResourceManagerConfig& config = {});
  ResourceManager(const ResourceManager&) = delete;
  ResourceManager& operator=(const ResourceManager&) = delete;
  /// Logs every target still held as a leak (a warning each), then deletes everything.
  ~ResourceManager();

  /// A target for `key`, intermediate (transient). Contents are undefined (a reused target keeps
  /// old pixels); sampling state is reset to linear filtering and clamp-to-edge. An Error for a
  /// zero or negative size, a size past GL_MAX_TEXTURE_SIZE, or a failed allocation.
  [[nodiscard]] Result<TargetHandle> acquire(const TargetKey& key);
  /// Same, assigned to `owner` (non-zero) from the start.
  [[nodiscard]] Result<TargetHandle> acquire(const TargetKey& key, OwnerId owner);

  /// Assigns a held target to `owner` (non-zero); false (and a warning) for a stale handle.
  bool assign(TargetHandle handle, OwnerId owner);
  /// Makes an assigned target intermediate again; false (and a warning) for a stale handle.
  bool unassign(TargetHandle handle);
  /// Gives a held target back: it becomes idle, its handle stale. False (and a warning) for a
  /// stale or zero handle, so a double release is harmless.
  bool release(TargetHandle handle);
  /// Releases every target assigned to `owner`; returns how many.
  std::size_t release_owner(OwnerId owner);

  /// The target's GL names, or nullptr for a stale/zero handle. The pointer stays valid while
  /// the handle is held.
  [[nodiscard]] const RenderTarget* get(TargetHandle handle) const;
  /// A held target's state (intermediate/assigned), TargetState::none for a stale handle.
  [[nodiscard]] TargetState state(TargetHandle handle) const;
  /// A held target's owner (0 when intermediate or stale).
  [[nodiscard]] OwnerId owner(TargetHandle handle) const;

  /// Expires idle targets whose idle time has reached the lifetime (now − released ≥ lifetime):
  /// onto the top of the free stack; a full stack first deletes its lowest duplicate (a target whose
  /// key has another copy there or is the one coming in), else its bottom. Returns how many expired.
  std::size_t update();
  /// Deletes every idle and free-stack target now. Returns how many.
  std::size_t trim();

  /// The counters.
  [[nodiscard]] const ResourceStats& stats() const { return stats_; }
  /// The configuration with defaults filled in.
  [[nodiscard]] const ResourceManagerConfig& config() const { return config_; }
  /// Handles of every target still held (intermediate or assigned): leaks, at shutdown.
  [[nodiscard]] std::vector<TargetHandle> held() const;
  /// Logs each held target as a warning; returns how many.
  std::size_t report_leaks() const;

 private:
  struct Slot {
    gl::Texture texture;
    gl::Framebuffer framebuffer;
    RenderTarget target;
    TargetState state = TargetState::none;
    std::uint32_t generation = 1;
    OwnerId owner = 0;
    Microseconds released_at{0};
    std::uint32_t key_index = 0;  // into stats_.keys
  };

  Result<TargetHandle> acquire_as(const TargetKey& key, OwnerId owner);
  Slot* lookup(TargetHandle handle);
  const Slot* lookup(TargetHandle handle) const;
  TargetHandle handle_of(std::uint32_t index) const;
  CategoryStats& category(TargetState state);
  void enter(Slot& slot, TargetState state);
  void leave(Slot& slot);
  void destroy(std::uint32_t index);
  Status allocate(Slot& slot, const TargetKey& key);
  std::uint32_t key_index(const TargetKey& key);
  std::size_t eviction_victim(std::uint32_t incoming);

  Clock& clock_;
  Logger& logger_;
  ResourceManagerConfig config_;
  int max_texture_size_ = 0;
  std::deque<Slot> slots_;                       // deque: RenderTarget pointers survive growth
  std::vector<std::uint32_t> empty_slots_;       // slots without GL objects, for reuse
  std::vector<std::uint32_t> idle_;              // idle slots, oldest release first
  std::vector<std::uint32_t> free_stack_;        // bottom first
  std::vector<std::uint32_t> stack_key_counts_;  // eviction_victim()'s scratch, per key index
  ResourceStats stats_;
};

}  // namespace herd::render
