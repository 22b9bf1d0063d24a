#pragma once
/// Contract checks for herd::ecs.
///
/// HERD_ECS_ASSERT(condition, message) aborts with the message, the file and the line when the
/// condition fails. It is active when NDEBUG is not defined (debug builds) or when
/// HERD_ECS_ENABLE_ASSERTS is defined (herd's own tests define it, so the checks are exercised in
/// every build type); HERD_ECS_DISABLE_ASSERTS turns it off regardless. Define the switches the
/// same way in every translation unit of a program: the headers are inline code.

#include <cstdio>
#include <cstdlib>

#if defined(HERD_ECS_DISABLE_ASSERTS)
#define HERD_ECS_ASSERTS_ON 0
#elif defined(HERD_ECS_ENABLE_ASSERTS) || !defined(NDEBUG)
#define HERD_ECS_ASSERTS_ON 1
#else
#define HERD_ECS_ASSERTS_ON 0
#endif

namespace herd::ecs::internal {

/// Prints a failed contract check and aborts.
[[noreturn]] inline void assert_fail(const char* message, const char* condition, const char* file,
                                     int line) noexcept {
  std::fprintf(stderr, "herd::ecs: %s (%s) at %s:%d\n", message, condition, file, line);
  std::abort();
}

}  // namespace herd::ecs::internal

#if HERD_ECS_ASSERTS_ON
#define HERD_ECS_ASSERT(condition, message) \
  ((condition) ? static_cast<void>(0)       \
               : ::herd::ecs::internal::assert_fail(message, #condition, __FILE__, __LINE__))
#else
#define HERD_ECS_ASSERT(condition, message) static_cast<void>(0)
#endif
