#pragma once
/// Entity ids: a 20-bit index into the registry's slots and a 12-bit version of that slot.
///
/// Destroying an entity bumps the version of its slot, so the old id no longer passes
/// Registry::valid(); the slot's index is then recycled by a later create(). Versions wrap around
/// modulo 4096: an id whose slot has been destroyed exactly 4096·k times since (k ≥ 1) compares
/// equal to the slot's current id again. That is the price of 32-bit ids (EnTT makes the same
/// trade); code that keeps ids across thousands of recyclings of one slot should also keep its
/// own generation.

#include <cstdint>

#include "herd/ecs/fwd.hpp"

namespace herd::ecs {

enum class entity : std::uint32_t {};

/// Bit layout of an entity id.
struct entity_traits {
  /// Bits of the index part (low bits).
  static constexpr std::uint32_t index_bits = 20;
  /// Bits of the version part (high bits).
  static constexpr std::uint32_t version_bits = 12;
  /// Mask of the index part.
  static constexpr std::uint32_t index_mask = (1u << index_bits) - 1u;
  /// Mask of the version part, shifted down.
  static constexpr std::uint32_t version_mask = (1u << version_bits) - 1u;
  /// Number of usable indices; the all-ones index is reserved for `null`.
  static constexpr std::uint32_t max_entities = index_mask;
};

/// The id as its underlying integer.
[[nodiscard]] constexpr std::uint32_t to_integral(entity e) noexcept { return static_cast<std::uint32_t>(e); }

/// The index part of an id.
[[nodiscard]] constexpr std::uint32_t to_index(entity e) noexcept {
  return to_integral(e) & entity_traits::index_mask;
}

/// The version part of an id.
[[nodiscard]] constexpr std::uint32_t to_version(entity e) noexcept {
  return to_integral(e) >> entity_traits::index_bits;
}

/// Builds an id from an index and a version (both masked to their widths).
[[nodiscard]] constexpr entity make_entity(std::uint32_t index, std::uint32_t version) noexcept {
  return entity{(index & entity_traits::index_mask) |
                ((version & entity_traits::version_mask) << entity_traits::index_bits)};
}

/// The version after `version`, wrapping from 4095 to 0.
[[nodiscard]] constexpr std::uint32_t next_version(std::uint32_t version) noexcept {
  return (version + 1u) & entity_traits::version_mask;
}

/// The id that never names an entity: every bit set (index 0xFFFFF is never handed out).
inline constexpr entity null{0xFFFFFFFFu};

}  // namespace herd::ecs
