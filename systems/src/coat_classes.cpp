#include "herd/systems/coat_classes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace herd::systems {
namespace {

// "12.5 MiB (13107200 bytes)"
std::string describe_budget(std::uint64_t bytes) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3g MiB (%llu bytes)", static_cast<double>(bytes) / (1024.0 * 1024.0),
                static_cast<unsigned long long>(bytes));
  return text;
}

}  // namespace

std::vector<int> coat_class_sizes(int largest, int classes) {
  std::vector<int> sizes{largest};
  while (static_cast<int>(sizes.size()) < std::min(classes, max_coat_classes) &&
         sizes.back() / 2 >= min_coat_class_size)
    sizes.push_back(sizes.back() / 2);
  return sizes;
}

int coat_class_layers(int coats, int max_array_layers) {
  const int slots = max_array_layers - 1;
  return coats + (coats + slots - 1) / slots;
}

Result<CoatClassPlan> plan_coat_classes(std::uint64_t budget, int horses, int largest,
                                        render::CoatFormat format, int max_array_layers, int classes) {
  if (horses < 1) return Error{"coat classes: horses: " + std::to_string(horses) + " (at least 1)"};
  if (largest < 1 || (largest & (largest - 1)) != 0)
    return Error{"coat classes: size: " + std::to_string(largest) + " is not a power of two"};
  if (max_array_layers < 2) return Error{"coat classes: max_array_layers: at least 2"};
  const std::vector<int> sizes = coat_class_sizes(largest, classes);
  const auto bytes_of = [&](int size, int coats) {
    return static_cast<std::uint64_t>(coat_class_layers(coats, max_array_layers)) *
           static_cast<std::uint64_t>(render::coat_bytes(size, format));
  };
  // The most coats of `size` (at most a horse each) that `bytes` hold with their base layers.
  const auto coats_within = [&](int size, std::uint64_t bytes) {
    const auto coat = static_cast<std::uint64_t>(render::coat_bytes(size, format));
    int coats = static_cast<int>(std::min<std::uint64_t>(static_cast<std::uint64_t>(horses), bytes / coat));
    while (coats > 0 && bytes_of(size, coats) > bytes) --coats;
    return coats;
  };
  // The smallest class first: a layer for every horse, or as many as the budget holds.
  std::vector<int> capacities(sizes.size(), 0);
  capacities.back() = coats_within(sizes.back(), budget);
  if (capacities.back() == 0) {
    return Error{"texture budget: " + describe_budget(budget) + " holds no " + std::to_string(sizes.back()) +
                 "px " + std::string(render::to_string(format)) + " coat (one takes " +
                 std::to_string(bytes_of(sizes.back(), 1)) + " bytes with its array's base layer)"};
  }
  std::uint64_t left = budget - bytes_of(sizes.back(), capacities.back());
  // Then equal shares of the rest to the larger classes, smallest first: a class that needs less
  // than its share (a layer a horse) leaves the difference to the larger ones.
  for (std::size_t k = sizes.size() - 1; k-- > 0;) {
    capacities[k] = coats_within(sizes[k], left / (k + 1));
    if (capacities[k] > 0) left -= bytes_of(sizes[k], capacities[k]);
  }
  CoatClassPlan plan;
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    if (capacities[k] == 0) continue;
    plan.sizes.push_back(sizes[k]);
    plan.capacities.push_back(capacities[k]);
    plan.bytes += bytes_of(sizes[k], capacities[k]);
  }
  return plan;
}

bool CoatClassJob::validate() const {
  const std::size_t n = screen_px.size();
  if (visible.size() != n || previous.size() != n || order.size() != n || classes.size() != n) return false;
  if (sizes.empty() || sizes.size() > static_cast<std::size_t>(max_coat_classes) ||
      capacities.size() != sizes.size())
    return false;
  for (std::size_t k = 1; k < sizes.size(); ++k) {
    if (sizes[k] >= sizes[k - 1]) return false;
  }
  if (!(texels_per_pixel > 0.0f) || !std::isfinite(texels_per_pixel)) return false;
  return coarsen_band > 0.0f && coarsen_band <= 1.0f;
}

bool CoatClassJob::run() const {
  if (!validate()) return false;
  const std::size_t n = screen_px.size();
  const auto count = static_cast<int>(sizes.size());
  const int smallest = count - 1;
  // What each horse wants, before the capacities.
  for (std::size_t i = 0; i < n; ++i) {
    const int held = previous[i] < count ? int{previous[i]} : -1;
    if (visible[i] == 0) {
      classes[i] = static_cast<std::uint8_t>(held >= 0 ? held : smallest);
      continue;
    }
    const float needed = std::max(0.0f, screen_px[i]) * texels_per_pixel;
    int wanted = 0;  // the smallest class whose edge covers the need, else the largest
    while (wanted < smallest && static_cast<float>(sizes[static_cast<std::size_t>(wanted + 1)]) >= needed)
      ++wanted;
    if (held >= 0 && wanted > held) {
      // Smaller than its coat now: only as far as the band allows.
      int smaller = held;
      while (smaller < wanted &&
             static_cast<float>(sizes[static_cast<std::size_t>(smaller + 1)]) * coarsen_band >= needed)
        ++smaller;
      wanted = smaller;
    }
    classes[i] = static_cast<std::uint8_t>(wanted);
  }
  // The capacities: largest on screen first (those out of view last), each in its class or the
  // next smaller one with room.
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (visible[a] != visible[b]) return visible[a] > visible[b];
    if (screen_px[a] != screen_px[b]) return screen_px[a] > screen_px[b];
    return a < b;
  });
  int used[max_coat_classes] = {};
  for (const std::uint32_t i : order) {
    int chosen = classes[i];
    while (chosen < count && used[chosen] >= capacities[static_cast<std::size_t>(chosen)]) ++chosen;
    if (chosen == count) {
      classes[i] = no_coat_class;
      continue;
    }
    ++used[chosen];
    classes[i] = static_cast<std::uint8_t>(chosen);
  }
  return true;
}

}  // namespace herd::systems
