#pragma once
/// The registry contract herd's systems are written against.
///
/// `RegistryFor<R, Cs...>` holds when R offers, for the component types Cs, the operations
/// create, destroy, valid, emplace, get, try_get, remove, all_of and
/// `view<Cs...>().each(fn(entity, Cs&...))`, spelled as in EnTT's `entt::registry` (entity type
/// as `R::entity_type`). Every operation is a subset of EnTT's API, so a system constrained by
/// it compiles unchanged against EnTT, herd::ecs::Registry, or any registry with those members.
///
/// Tag types (empty Cs) follow EnTT: they are emplaced without arguments, only their presence is
/// asked for (no get/try_get), and each() does not pass them.

#include <concepts>
#include <type_traits>
#include <utility>

#include "herd/ecs/registry.hpp"

namespace herd::ecs {

namespace internal {

/// A list of types.
template <class... Ts>
struct type_list {};

template <class... A, class... B>
type_list<A..., B...> operator+(type_list<A...>, type_list<B...>);

/// The types of Cs that each() passes (the non-empty ones), in order.
template <class... Cs>
using passed_list =
    decltype((type_list<>{} + ... + std::conditional_t<std::is_empty_v<Cs>, type_list<>, type_list<Cs>>{}));

/// A callable with exactly the signature each() must accept: fn(entity, Cs&...).
template <class E, class List>
struct each_probe;
template <class E, class... Cs>
struct each_probe<E, type_list<Cs...>> {
  void operator()(E, Cs&...) const noexcept {}
};

// clang-format 14 breaks concept conjunctions across lines badly; these are laid out by hand.
// clang-format off

/// The entity operations of the contract.
template <class R>
concept registry_entities = requires(R& r, typename R::entity_type e) {
  { r.create() } -> std::same_as<typename R::entity_type>;
  r.destroy(e);
  { r.valid(e) } -> std::convertible_to<bool>;
};

/// The operations on a tag component: emplaced without arguments, asked for, removed.
template <class R, class C>
concept registry_tag = requires(R& r, typename R::entity_type e) {
  r.template emplace<C>(e);
  r.template remove<C>(e);
  { r.template all_of<C>(e) } -> std::convertible_to<bool>;
};

/// The operations on a component with a value.
template <class R, class C>
concept registry_value = requires(R& r, typename R::entity_type e, C&& c) {
  r.template emplace<C>(e, std::move(c));
  { r.template get<C>(e) } -> std::same_as<C&>;
  { r.template try_get<C>(e) } -> std::same_as<C*>;
  r.template remove<C>(e);
  { r.template all_of<C>(e) } -> std::convertible_to<bool>;
};

/// The operations on one component type, tag or value.
template <class R, class C>
concept registry_component =
    (std::is_empty_v<C> && registry_tag<R, C>) || (!std::is_empty_v<C> && registry_value<R, C>);

/// view<Cs...>().each(fn(entity, Cs&...)) for the non-empty Cs.
template <class R, class... Cs>
concept registry_view = requires(R& r) {
  r.template view<Cs...>().each(each_probe<typename R::entity_type, passed_list<Cs...>>{});
};

}  // namespace internal

/// R is a registry that systems over the components Cs can run on (see the header comment).
template <class R, class... Cs>
concept RegistryFor =
    requires { typename R::entity_type; } &&
    internal::registry_entities<R> &&
    (internal::registry_component<R, Cs> && ...) &&
    (sizeof...(Cs) == 0 || internal::registry_view<R, Cs...>);

// clang-format on

namespace internal {
struct concept_check_value {
  float x, y, z;
};
struct concept_check_tag {};
}  // namespace internal

static_assert(RegistryFor<Registry>);
static_assert(RegistryFor<Registry, internal::concept_check_value, internal::concept_check_tag>);

}  // namespace herd::ecs
