#pragma once
// What every platform does once its context is current: check for GL 4.5 core, read the
// driver's description and limits, and route GL debug output to the logger.

#include "herd/anim/result.hpp"
#include "herd/render/context.hpp"
#include "herd/render/log.hpp"

namespace herd::render::platform {

/// Fills `info` (platform already set) from the current context; an Error when the context is
/// not GL 4.5 core. With `debug`, installs the debug callback with `logger` as its user data.
Status finish_context_setup(ContextInfo& info, bool debug, Logger& logger);

/// Removes the debug callback from the current context (before the logger may go away).
void remove_debug_output();

}  // namespace herd::render::platform
