#include "herd/systems/horse_roll.hpp"

#include <algorithm>
#include <cassert>
#include <utility>

#include <glm/gtc/constants.hpp>
#include <nlohmann/json.hpp>

namespace herd::systems {

namespace {

bool in_subtree(std::string_view path, std::string_view root) {
  return path.size() > root.size() && path.starts_with(root) && path[root.size()] == '/';
}

float as_float(double x) { return static_cast<float>(x); }

glm::vec3 vec3_of(const Vec3Parameter& v, const std::vector<double>& values) {
  return {as_float(values[v.axes[0]]), as_float(values[v.axes[1]]), as_float(values[v.axes[2]])};
}

void apply_bound(const BoundParameter& b, const std::vector<double>& values, glm::vec3& out) {
  for (int a = 0; a < 3; ++a) {
    if (b.axes[static_cast<std::size_t>(a)]) out[a] = as_float(values[*b.axes[static_cast<std::size_t>(a)]]);
  }
}

// True when the bounds leave no room on some axis (min above max).
bool empty_bounds(const render::ProceduralTexture& t) {
  for (int axis = 0; axis < 3; ++axis) {
    if (t.bounds_min[axis] > t.bounds_max[axis]) return true;
  }
  return false;
}

bool enabled(ParameterId flag, const std::vector<double>& values) { return values[flag] >= 0.5; }

void add_operations(const std::vector<SkeletonModifierSpec>& modifiers, const std::vector<double>& values,
                    const ShapeValues& shape, anim::SkeletonModifier& out) {
  for (const SkeletonModifierSpec& m : modifiers) {
    if (!enabled(m.enabled, values)) continue;
    const double input = m.input == ShapeValue::height   ? shape.height
                         : m.input == ShapeValue::weight ? shape.weight
                                                         : shape.tail;
    for (const BoneOperationSpec& op : m.operations) {
      glm::dvec3 v = op.base + input * op.gain;
      for (const std::string& bone : op.bones) {
        switch (op.op) {
          case anim::BoneOp::scale:
            // Clamped so that no draw can flip or collapse a bone.
            v = glm::clamp(v, glm::dvec3(0.01), glm::dvec3(100.0));
            out.scale_bone(bone, glm::vec3(v), op.scale_children);
            break;
          case anim::BoneOp::translate:
            out.translate_bone(bone, glm::vec3(v));
            break;
          case anim::BoneOp::rotate:
            out.rotate_bone(bone, glm::vec3(v * (glm::pi<double>() / 180.0)));
            break;
        }
      }
    }
  }
}

}  // namespace

std::optional<double> HorseRoll::value(std::string_view path) const {
  for (const RolledValue& v : values) {
    if (v.path == path) return v.value;
  }
  return std::nullopt;
}

std::size_t choose_subsystem(const Recipe& recipe, std::uint64_t seed) {
  assert(!recipe.subsystems.empty() && "choose_subsystem: a recipe has at least one subsystem");
  double total = 0.0;
  for (const Subsystem& s : recipe.subsystems) total += s.weight;
  Rng rng(stream_seed(seed, "/subsystems"));
  const double u = rng.uniform01() * total;
  double cumulative = 0.0;
  for (std::size_t i = 0; i < recipe.subsystems.size(); ++i) {
    cumulative += recipe.subsystems[i].weight;
    if (u < cumulative) return i;
  }
  return recipe.subsystems.size() - 1;  // only reached through rounding at the very top
}

HorseRoll roll_horse(const Recipe& recipe, std::uint64_t seed) { return roll_horse(recipe, seed, {}); }

HorseRoll roll_horse(const Recipe& recipe, std::uint64_t seed, const RollOverrides& overrides) {
  assert((!overrides.subsystem || *overrides.subsystem < recipe.subsystems.size()) &&
         "roll_horse: the overriding subsystem is one of the recipe's");
  HorseRoll roll;
  roll.seed = seed;
  roll.subsystem_index = overrides.subsystem ? *overrides.subsystem : choose_subsystem(recipe, seed);
  const Subsystem& sub = recipe.subsystems[roll.subsystem_index];
  roll.subsystem = sub.name;

  std::vector<double> values = recipe.parameters.roll(seed);
  if (overrides.shape) {
    const float by_value[shape_value_count] = {overrides.shape->height, overrides.shape->weight,
                                               overrides.shape->tail};
    for (int v = 0; v < shape_value_count; ++v) values[recipe.shape[static_cast<std::size_t>(v)]] = by_value[v];
  }
  const auto params = recipe.parameters.parameters();
  for (std::size_t i = 0; i < params.size(); ++i) {
    const std::string& path = params[i].path;
    if (in_subtree(path, "/shape") || in_subtree(path, "/skeleton_modifiers") || in_subtree(path, sub.path)) {
      roll.values.push_back({path, values[i]});
    }
  }

  roll.shape.height = as_float(values[recipe.shape[static_cast<std::size_t>(ShapeValue::height)]]);
  roll.shape.weight = as_float(values[recipe.shape[static_cast<std::size_t>(ShapeValue::weight)]]);
  roll.shape.tail = as_float(values[recipe.shape[static_cast<std::size_t>(ShapeValue::tail)]]);

  roll.texture.modifiers.reserve(sub.texture_modifiers.size());
  for (const TextureModifierSpec& spec : sub.texture_modifiers) {
    render::TextureModifier m;
    m.enabled = enabled(spec.enabled, values);
    m.lightness = as_float(values[spec.lightness]);
    m.saturation = as_float(values[spec.saturation]);
    m.image_masks = spec.image_masks;
    m.procedural.reserve(spec.procedural.size());
    for (const ProceduralSpec& p : spec.procedural) {
      render::ProceduralTexture t;
      t.frequency = vec3_of(p.frequency, values);
      t.displacement = vec3_of(p.displacement, values);
      t.threshold = as_float(values[p.threshold]);
      t.sharpness = as_float(values[p.sharpness]);
      t.distortion = as_float(values[p.distortion]);
      apply_bound(p.bounds_min, values, t.bounds_min);
      apply_bound(p.bounds_max, values, t.bounds_max);
      t.bounds_falloff = as_float(values[p.bounds_falloff]);
      // Bounds bound to other rolled values can come out empty (a sock reaching above the dark
      // legs that start at its top): such a mask covers nothing, and the union loses nothing
      // without it.
      if (empty_bounds(t)) continue;
      m.procedural.push_back(t);
    }
    // A modifier whose every procedural mask is empty paints nothing: without procedural masks
    // it would paint its whole image mask instead.
    if (!spec.procedural.empty() && m.procedural.empty()) m.enabled = false;
    for (int r = 1; r < spec.repeat; ++r) roll.texture.modifiers.push_back(m);
    roll.texture.modifiers.push_back(std::move(m));
  }

  add_operations(recipe.skeleton_modifiers, values, roll.shape, roll.skeleton);
  add_operations(sub.skeleton_modifiers, values, roll.shape, roll.skeleton);
  return roll;
}

std::string roll_report_json(const HorseRoll& roll, int indent) {
  nlohmann::ordered_json report;
  report["seed"] = roll.seed;
  report["subsystem"] = roll.subsystem;
  report["shape"] = {{"height", roll.shape.height}, {"weight", roll.shape.weight}, {"tail", roll.shape.tail}};
  int enabled = 0;
  for (const render::TextureModifier& m : roll.texture.modifiers) enabled += m.enabled ? 1 : 0;
  report["enabled_texture_modifiers"] = enabled;
  report["bone_operations"] = roll.skeleton.operations().size();
  nlohmann::ordered_json values = nlohmann::ordered_json::object();
  for (const RolledValue& v : roll.values) values[v.path] = v.value;
  report["values"] = std::move(values);
  return report.dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace herd::systems
