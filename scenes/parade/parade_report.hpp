#pragma once
// stats.json, the parade's report, apart from its loop: what a run did, read from the Parade's
// accessors.

#include <string>

#include "parade.hpp"

namespace herd::scenes {

/// The run as JSON (what `herd parade --out` writes as stats.json): frame times (median, p99,
/// mean, max, per stage), variations generated, recycles, texture memory, resource manager
/// counters, the options and the renderer.
[[nodiscard]] std::string parade_report_json(const Parade& parade, int indent = 2);

}  // namespace herd::scenes
