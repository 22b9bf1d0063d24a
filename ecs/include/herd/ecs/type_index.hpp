#pragma once
/// Dense small integers for types, used to index a registry's pools and its context.
///
/// Each distinct type gets the next number the first time it is asked for, for the whole
/// program (thread-safe). The numbers are not stable across runs and not shared across shared
/// libraries that each instantiate the template.

#include <atomic>
#include <cstdint>
#include <type_traits>

namespace herd::ecs::internal {

inline std::uint32_t next_type_index() noexcept {
  static std::atomic<std::uint32_t> next{0};
  return next.fetch_add(1, std::memory_order_relaxed);
}

/// The number of the type T (cv and references ignored).
template <class T>
[[nodiscard]] std::uint32_t type_index() noexcept {
  if constexpr (!std::is_same_v<T, std::remove_cvref_t<T>>) {
    return type_index<std::remove_cvref_t<T>>();
  } else {
    static const std::uint32_t index = next_type_index();
    return index;
  }
}

}  // namespace herd::ecs::internal
