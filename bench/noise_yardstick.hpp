#pragma once
// The yardstick issue 4 §7 gives for a variation's cost: one full-screen 1024² pass of 3D
// simplex noise. A variation's time in such passes, measured around it on the same machine in
// the same minute, moves far less between the hours of a shared machine than its milliseconds
// do, and says what a target set in milliseconds for another machine's noise pass means here.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <vector>

#include <epoxy/gl.h>

#include "herd/render/procedural_pass.hpp"
#include "herd/render/resource_manager.hpp"

namespace herd::bench {

/// The median of `passes` full-screen 1024² simplex-noise passes into an r32f target, in ms
/// (0 if the probe cannot be set up). Needs a current GL context.
inline double noise_pass_ms(render::ResourceManager& resources, int passes = 15) {
  auto probe = render::NoiseProbe::create();
  auto target = resources.acquire({1024, 1024, render::TextureFormat::r32f, false});
  if (!probe || !target) return 0.0;
  const render::RenderTarget& rt = *resources.get(*target);
  const auto pass = [&] {
    probe->render(rt, {0.3f, 0.2f, 0.1f}, {0.01f, 0.0f, 0.0f}, {0.0f, 0.01f, 0.0f});
    glFinish();
  };
  pass();  // llvmpipe compiles the shader at its first draw
  std::vector<double> ms;
  for (int i = 0; i < passes; ++i) {
    const auto start = std::chrono::steady_clock::now();
    pass();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  resources.release(*target);
  std::nth_element(ms.begin(), ms.begin() + static_cast<std::ptrdiff_t>(ms.size() / 2), ms.end());
  return ms[ms.size() / 2];
}

/// Adds `state`'s counters noise_pass_ms (the yardstick, the mean of its medians before and after
/// the timed loop) and noise_passes (`ms_per_iteration` in such passes).
template <typename State>
void report_noise_passes(State& state, double ms_per_iteration, double before_ms, double after_ms) {
  const double yardstick = 0.5 * (before_ms + after_ms);
  state.counters["noise_pass_ms"] = yardstick;
  state.counters["noise_passes"] = yardstick > 0.0 ? ms_per_iteration / yardstick : 0.0;
}

}  // namespace herd::bench
