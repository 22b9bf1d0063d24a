#include "coat_memory.hpp"

#include <algorithm>
#include <cstdio>

namespace herd::scenes {

std::string describe_bytes(std::uint64_t bytes) {
  const double mib = static_cast<double>(bytes) / (1024.0 * 1024.0);
  char text[32];
  std::snprintf(text, sizeof text, "%.0f MiB", mib);
  return text;
}

int largest_coat_size(int requested, int base_width) {
  if (requested > 0) return requested;
  int size = auto_texture_size;
  while (size > base_width && size > min_auto_texture_size) size /= 2;
  return size;
}

Result<ParadeCoats> plan_parade_coats(int largest, int horses, std::uint64_t budget,
                                      render::CoatFormat format, int classes) {
  Result<systems::CoatClassPlan> plan =
      systems::plan_coat_classes(budget, horses, largest, format, coat_array_layers, classes);
  if (!plan) return plan.error();
  ParadeCoats coats;
  coats.plan = std::move(plan).value();
  const std::vector<int>& sizes = coats.plan.sizes;
  const std::vector<int>& capacities = coats.plan.capacities;
  // Each class in arrays of at most coat_array_layers layers, each with its own base layer.
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    for (int left = capacities[k]; left > 0;) {
      const int slots = std::min(left, coat_array_layers - 1);
      if (coats.first_slots == 0) {
        coats.first_slots = slots;
      } else {
        coats.more.push_back({sizes[k], slots});
      }
      left -= slots;
    }
  }
  coats.initial_size = sizes.back();
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    if (capacities[k] >= horses) {
      coats.initial_size = sizes[k];
      break;
    }
  }
  return coats;
}

std::uint64_t every_class_budget(int largest, int horses, render::CoatFormat format, int classes) {
  std::uint64_t bytes = 0;
  for (const int size : systems::coat_class_sizes(largest, classes)) {
    bytes += static_cast<std::uint64_t>(systems::coat_class_layers(horses, coat_array_layers)) *
             render::coat_bytes(size, format);
  }
  return bytes;
}

}  // namespace herd::scenes
