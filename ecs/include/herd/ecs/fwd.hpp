#pragma once
/// Forward declarations of herd::ecs's public types.

#include <cstdint>

namespace herd::ecs {

/// A 32-bit entity id: 20-bit index, 12-bit version (see entity.hpp).
enum class entity : std::uint32_t;

/// Dense set of entities with a paged sparse index (see sparse_set.hpp).
class sparse_set;

/// A sparse set that also stores one T per entity (see storage.hpp).
template <class T>
class storage;

/// Iterates the entities that have every component in Ts (see view.hpp).
template <class... Ts>
class view;

/// Per-world singletons keyed by type (see context.hpp).
class context;

/// Owns entities, component pools and the context (see registry.hpp).
class Registry;

}  // namespace herd::ecs
