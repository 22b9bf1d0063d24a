#include "parade_report.hpp"

#include <cstdio>

#include <nlohmann/json.hpp>

#include "frame_image.hpp"
#include "walk_report.hpp"

namespace herd::scenes {

std::string parade_report_json(const Parade& parade, int indent) {
  const ParadeStats stats = parade.stats();
  const ParadeOptions& o = parade.options();
  const render::ContextInfo& info = parade.context_info();
  const render::ResourceStats& r = stats.resources;
  const auto category = [](const render::CategoryStats& c) {
    return nlohmann::json{{"targets", c.targets}, {"bytes", c.bytes}};
  };
  nlohmann::json report;
  report["frames"] = stats.frames;
  report["frame_ms"] = {
      {"median", stats.frame_ms_median},
      {"p99", stats.frame_ms_p99},
      {"mean", stats.frame_ms_mean},
      {"max", stats.frame_ms_max},
      {"p99_over_median", stats.frame_ms_median > 0.0 ? stats.frame_ms_p99 / stats.frame_ms_median : 0.0},
      {"simulation_median", stats.simulation_ms_median},
      {"variation_median", stats.variation_ms_median},
      {"render_median", stats.render_ms_median}};
  report["variations_generated"] = stats.counters.variations_generated;
  report["lookahead_hits"] = stats.counters.lookahead_hits;
  report["variations_failed"] = stats.counters.failed;
  report["recycles"] = stats.counters.recycles;
  report["walk"] = foot_lock_json(parade.foot_lock());
  report["last_frame"] = {
      {"culled", stats.culled}, {"unposed", stats.unposed}, {"drawn_per_level", stats.drawn_per_level}};
  report["layer_copies"] = stats.counters.layer_copies;
  nlohmann::json classes = nlohmann::json::array();
  for (const CoatClassStats& c : stats.coat_classes) {
    classes.push_back({{"size", c.size},
                       {"layers", c.layers},
                       {"capacity", c.capacity},
                       {"coats", c.coats},
                       {"bytes_per_horse", c.layer_bytes}});
  }
  report["texture_memory"] = {{"texture_size", o.texture_size},
                              {"coat_format", std::string(render::to_string(o.coat_format))},
                              {"budget_bytes", o.texture_budget},
                              {"layers", parade.texture_layers()},
                              {"layer_bytes", render::coat_bytes(o.texture_size, o.coat_format)},
                              {"classes", std::move(classes)},
                              {"coat_class_changes", stats.coat_class_changes},
                              {"array_bytes", stats.texture_array_bytes},
                              {"resource_bytes", stats.resource_bytes},
                              {"resource_bytes_peak", stats.resource_bytes_peak},
                              {"total_bytes", stats.texture_bytes}};
  report["resources"] = {{"assigned", category(r.assigned)},
                         {"intermediate", category(r.intermediate)},
                         {"idle", category(r.idle)},
                         {"free_stack", category(r.free_stack)},
                         {"live_textures", r.live_textures},
                         {"live_framebuffers", r.live_framebuffers},
                         {"hits", r.hits},
                         {"misses", r.misses},
                         {"expired", r.expired},
                         {"deleted", r.deleted}};
  report["options"] = {{"display", std::string(to_string(o.display))},
                       {"view", std::string(to_string(o.view))},
                       {"horses", o.horses},
                       {"seed", o.seed},
                       {"frames", o.frames},
                       {"out", o.out.string()},
                       {"model", parade.model_name()},
                       {"clip", parade.clip_name()},
                       {"foot_lock", o.foot_lock},
                       {"recipe", parade.recipe_name()},
                       {"size", std::to_string(o.size.width) + "x" + std::to_string(o.size.height)},
                       {"samples", o.samples},
                       {"texture_size", o.texture_size},
                       {"coat_format", std::string(render::to_string(o.coat_format))},
                       {"texture_budget", o.texture_budget},
                       {"coat_classes", o.coat_classes},
                       {"mask_scale", o.mask_scale},
                       {"variations", o.variations},
                       {"lod", o.lod},
                       {"lod_error", o.lod_error},
                       {"cull", o.cull},
                       {"time_scale", o.time_scale},
                       {"frame_rate", o.frame_rate},
                       {"simulated_clock", o.simulated_clock},
                       {"budget",
                        {{"max_per_frame", o.budget.max_per_frame},
                         {"milliseconds", o.budget.milliseconds},
                         {"steps_per_frame", o.budget.steps_per_frame},
                         {"lookahead", o.budget.lookahead}}}};
  report["renderer"] = {{"platform", std::string(render::to_string(info.platform))},
                        {"vendor", info.vendor},
                        {"renderer", info.renderer},
                        {"version", info.version}};
  if (!parade.last_frame().pixels.empty()) {
    char hash[20];
    std::snprintf(hash, sizeof hash, "%016llx",
                  static_cast<unsigned long long>(frame_hash(parade.last_frame())));
    report["last_frame_hash"] = hash;
  }
  return report.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace herd::scenes
