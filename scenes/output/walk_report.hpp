#pragma once
// What every scene that walks a model says about its walk the same way: the status line
// (parade, soak, vary) and the report piece (stats.json, summary.json, report.json).

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "herd/anim/foot_lock.hpp"

namespace herd::scenes {

/// {"locked", "sliding_as_authored_m", "sliding_m"}: whether anim::lock_walk replaced the clip,
/// and the worst foot sliding per contact before and after, in metres (to 0.1 mm).
inline nlohmann::json foot_lock_json(const anim::WalkLock& lock) {
  const auto metres = [&](float units) { return std::round(units * lock.metres_per_unit * 1e4) / 1e4; };
  return {{"locked", lock.locked},
          {"sliding_as_authored_m", metres(lock.sliding_before)},
          {"sliding_m", metres(lock.sliding_after)}};
}

/// "walks its clip 'Walk'", and what foot locking did (anim::describe_lock).
inline std::string walk_note(const std::string& clip, const anim::WalkLock& lock) {
  const std::string locked = anim::describe_lock(lock);
  return "walks its clip '" + clip + "'" + (locked.empty() ? "" : ", " + locked);
}

}  // namespace herd::scenes
