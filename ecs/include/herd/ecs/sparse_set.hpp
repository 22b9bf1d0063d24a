#pragma once
/// A sparse set of entities: a paged sparse array from entity index to dense position, and a
/// dense array of the entities themselves. Removal swaps the last entity into the hole (O(1),
/// order not kept).
///
/// Every structural change (insert, remove, clear) bumps a counter. Views use it to cache how
/// long a prefix of two sets holds the same entities in the same order (see view.hpp) and to
/// notice changes made while they iterate. The set also keeps the positions touched by its last
/// few changes, so a view can tell whether a change only touched positions it has already passed.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "herd/ecs/assert.hpp"
#include "herd/ecs/entity.hpp"

namespace herd::ecs {

class sparse_set {
 public:
  /// Returned by find() for an entity that is not in the set.
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  /// Sparse entries per page.
  static constexpr std::size_t page_size = 4096;
  /// Structural changes whose positions are remembered.
  static constexpr std::size_t change_log_size = 8;

  sparse_set() = default;
  sparse_set(const sparse_set&) = delete;
  sparse_set& operator=(const sparse_set&) = delete;
  sparse_set(sparse_set&&) noexcept = default;
  sparse_set& operator=(sparse_set&&) noexcept = default;
  virtual ~sparse_set() = default;

  /// Number of entities in the set.
  [[nodiscard]] std::size_t size() const noexcept { return dense_.size(); }
  /// Whether the set holds no entity.
  [[nodiscard]] bool empty() const noexcept { return dense_.empty(); }
  /// The packed entities, in dense order.
  [[nodiscard]] const entity* data() const noexcept { return dense_.data(); }
  /// First entity in dense order.
  [[nodiscard]] const entity* begin() const noexcept { return dense_.data(); }
  /// One past the last entity in dense order.
  [[nodiscard]] const entity* end() const noexcept { return dense_.data() + dense_.size(); }
  /// The entity at a dense position (position < size()).
  [[nodiscard]] entity at(std::size_t position) const noexcept { return dense_[position]; }

  /// Whether this exact id (index and version) is in the set; safe on any id.
  [[nodiscard]] bool contains(entity e) const noexcept { return find(e) != npos; }

  /// Dense position of `e`, or npos when this exact id is not in the set; safe on any id.
  [[nodiscard]] std::size_t find(entity e) const noexcept {
    const std::uint32_t index = to_index(e);
    const std::size_t page = index / page_size;
    if (page >= pages_.size() || !pages_[page]) return npos;
    const std::uint32_t slot = pages_[page][index % page_size];
    // A slot stores the dense position in its index bits and the entity's version above them.
    if (slot == empty_slot || (slot >> entity_traits::index_bits) != to_version(e)) return npos;
    return slot & entity_traits::index_mask;
  }

  /// Dense position of an entity that is in the set.
  [[nodiscard]] std::size_t index(entity e) const noexcept {
    const std::size_t position = find(e);
    HERD_ECS_ASSERT(position != npos, "entity is not in the set");
    return position;
  }

  /// Adds an entity that is not yet in the set, at the end of the dense array.
  void insert(entity e) { push_entity(e); }

  /// Removes `e` if it is in the set (the last entity moves into its place); returns whether it
  /// was there.
  virtual bool remove(entity e) {
    const std::size_t position = find(e);
    if (position == npos) return false;
    pop_entity(position);
    return true;
  }

  /// Removes every entity.
  virtual void clear() {
    for (const entity e : dense_) slot_of(to_index(e)) = empty_slot;
    dense_.clear();
    note_change(0);
  }

  /// Reserves room for `capacity` entities in the dense array.
  void reserve(std::size_t capacity) { dense_.reserve(capacity); }

  /// Counter bumped by every structural change.
  [[nodiscard]] std::uint64_t changes() const noexcept { return changes_; }

  /// Lowest dense position touched by the changes made since the counter read `since`, or 0 when
  /// those changes are too many to be remembered (which callers must treat as "anything moved").
  [[nodiscard]] std::size_t lowest_change_since(std::uint64_t since) const noexcept {
    if (changes_ - since > change_log_size) return 0;
    std::size_t lowest = npos;
    for (std::uint64_t c = since + 1; c <= changes_; ++c) {
      lowest = std::min(lowest, change_log_[c % change_log_size]);
    }
    return lowest;
  }

  /// Length of the longest common prefix of this set's and `other`'s dense arrays (the number of
  /// leading positions holding the same entity in both). Cached per other set and recomputed only
  /// after either set changed structurally. The cache makes this const member not safe to call
  /// from several threads at once on the same set.
  [[nodiscard]] std::size_t aligned_prefix(const sparse_set& other) const noexcept {
    for (auto& cached : align_cache_) {
      if (cached.other == &other) {
        if (cached.own_changes != changes_ || cached.other_changes != other.changes_) {
          cached = {&other, changes_, other.changes_, common_prefix(other)};
        }
        return cached.length;
      }
    }
    const align_entry fresh{&other, changes_, other.changes_, common_prefix(other)};
    if (align_cache_size_ < align_cache_.size()) {
      align_cache_[align_cache_size_++] = fresh;
    } else {
      align_cache_[align_cache_next_] = fresh;
      align_cache_next_ = (align_cache_next_ + 1) % align_cache_.size();
    }
    return fresh.length;
  }

 protected:
  /// Appends `e` to the dense array and points its sparse slot at it.
  void push_entity(entity e) {
    HERD_ECS_ASSERT(e != null, "null entity inserted into a set");
    HERD_ECS_ASSERT(!contains(e), "entity inserted twice into a set");
    std::uint32_t& slot = assure_slot(to_index(e));
    const std::size_t position = dense_.size();
    dense_.push_back(e);
    slot = static_cast<std::uint32_t>(position) | (to_version(e) << entity_traits::index_bits);
    note_change(position);
  }

  /// Removes the entity at `position`, moving the last entity into its place.
  void pop_entity(std::size_t position) noexcept {
    const entity removed = dense_[position];
    const entity last = dense_.back();
    dense_[position] = last;
    slot_of(to_index(last)) =
        static_cast<std::uint32_t>(position) | (to_version(last) << entity_traits::index_bits);
    slot_of(to_index(removed)) = empty_slot;
    dense_.pop_back();
    note_change(position);
  }

 private:
  static constexpr std::uint32_t empty_slot = 0xFFFFFFFFu;

  struct align_entry {
    const sparse_set* other = nullptr;
    std::uint64_t own_changes = 0;
    std::uint64_t other_changes = 0;
    std::size_t length = 0;
  };

  void note_change(std::size_t position) noexcept {
    ++changes_;
    change_log_[changes_ % change_log_size] = position;
  }

  std::uint32_t& slot_of(std::uint32_t index) noexcept {
    return pages_[index / page_size][index % page_size];
  }

  std::uint32_t& assure_slot(std::uint32_t index) {
    const std::size_t page = index / page_size;
    if (page >= pages_.size() || !pages_[page]) [[unlikely]]
      add_page(page);
    return pages_[page][index % page_size];
  }

  // Out of line: the insert path stays small enough to inline.
  [[gnu::noinline, gnu::cold]] void add_page(std::size_t page) {
    if (page >= pages_.size()) pages_.resize(page + 1);
    pages_[page] = std::make_unique<std::uint32_t[]>(page_size);
    std::fill_n(pages_[page].get(), page_size, empty_slot);
  }

  std::size_t common_prefix(const sparse_set& other) const noexcept {
    const std::size_t n = std::min(dense_.size(), other.dense_.size());
    const entity* a = dense_.data();
    const entity* b = other.dense_.data();
    std::size_t i = 0;
    // Compare in blocks without an early exit so the loop vectorises; refine inside the block
    // that differs.
    constexpr std::size_t block = 64;
    for (; i + block <= n; i += block) {
      std::uint32_t diff = 0;
      for (std::size_t j = 0; j < block; ++j) diff |= to_integral(a[i + j]) ^ to_integral(b[i + j]);
      if (diff != 0) break;
    }
    while (i < n && a[i] == b[i]) ++i;
    return i;
  }

  std::vector<std::unique_ptr<std::uint32_t[]>> pages_;
  std::vector<entity> dense_;
  std::uint64_t changes_ = 0;
  std::array<std::size_t, change_log_size> change_log_{};
  mutable std::array<align_entry, 4> align_cache_{};
  mutable std::size_t align_cache_size_ = 0;
  mutable std::size_t align_cache_next_ = 0;
};

}  // namespace herd::ecs
