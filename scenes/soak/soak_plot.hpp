#pragma once
// soak.png: both runs side by side, each quantity the soak samples (host RSS, tracked GPU bytes,
// the coat layers and the pool's categories, the driver's figure where it has one) as a line in
// MB over time. The drawing itself is scenes/plot.

#include <vector>

#include "herd/anim/model.hpp"
#include "soak.hpp"
#include "soak_runner.hpp"

namespace herd::scenes {

/// The soak's plot of `runs` (their verdicts from `summary` in the panels' titles), 1600 x 720.
[[nodiscard]] anim::Image soak_plot(const SoakOptions& options, const SoakSummary& summary,
                                    const std::vector<SoakRun>& runs);

}  // namespace herd::scenes
