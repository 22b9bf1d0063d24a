#pragma once
// The soak's report, apart from its runs: samples.csv (every sample of both runs) and
// summary.json (each run's figures, the per-horse memory and the verdict). The plot is
// soak_plot.hpp.

#include <span>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "soak.hpp"

namespace herd::scenes {

/// The CSV header line's column names, in order.
[[nodiscard]] std::span<const std::string_view> soak_csv_columns();
/// Every run's samples as CSV (header, then one line per sample, the run's name first; driver
/// figures empty where the driver gives none).
[[nodiscard]] std::string soak_csv(std::span<const SoakRun> runs);
/// The summary as JSON (`settings` is copied in as "settings").
[[nodiscard]] nlohmann::json soak_json(const SoakSummary& summary, const nlohmann::json& settings);

}  // namespace herd::scenes
