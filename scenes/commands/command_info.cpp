// `herd info FILE`: what a glTF model holds, as text or JSON.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "herd/anim/clip.hpp"
#include "herd/anim/foot_lock.hpp"
#include "herd/anim/gait.hpp"
#include "herd/anim/gltf.hpp"
#include "herd/anim/levels.hpp"
#include "herd/anim/skeleton.hpp"

namespace herd::cli {
namespace {

// A clip's frames: the key intervals of its most densely keyed channel (glTF stores times, not a
// frame rate).
std::size_t frame_count(const anim::RawClip& clip) {
  std::size_t keys = 0;
  for (const anim::RawChannel& channel : clip.channels) keys = std::max(keys, channel.times.size());
  return keys > 1 ? keys - 1 : keys;
}

std::size_t key_count(const anim::RawClip& clip) {
  std::size_t keys = 0;
  for (const anim::RawChannel& channel : clip.channels) keys += channel.times.size();
  return keys;
}

// Rounded for reading: millimetres and thousandths, as the text output prints them.
double rounded(double value, double per_unit) { return std::round(value * per_unit) / per_unit; }

// The locomotion herd derives from clip `index` (anim::analyse_gait, through
// anim::plan_walk_lock), in metres, and how far its feet slide, as authored and as herd walks
// it; an "error" member when the clip cannot be analysed.
nlohmann::json describe_gait(const anim::Model& model, std::size_t index,
                             const Result<anim::Skeleton>& skeleton, float metres) {
  if (!skeleton) return {{"error", skeleton.error().message}};
  // The clip's gait and its foot locking, found together.
  Result<anim::WalkLockPlan> plan = anim::plan_walk_lock(model, index);
  if (!plan) return {{"error", plan.error().message}};
  const anim::Gait& gait = plan->gait;
  const anim::WalkLock& lock = plan->lock;
  nlohmann::json duty = nlohmann::json::object();
  for (const anim::Foot& foot : gait.feet) {
    duty[skeleton->joint_names()[static_cast<std::size_t>(foot.joint)]] = rounded(foot.duty_factor, 1000.0);
  }
  return {{"root_motion", gait.root_motion},
          {"moves", gait.moves},
          {"forward", anim::forward_name(gait.forward)},
          {"speed_mps", rounded(gait.speed * metres, 1000.0)},
          {"stride_m", rounded(gait.stride * metres, 1000.0)},
          {"strides_per_cycle", gait.strides_per_cycle},
          {"ground_m", rounded(gait.ground * metres, 1000.0)},
          {"duty_factors", duty},
          {"sliding_m", rounded(lock.sliding_before * metres, 10000.0)},
          {"locked_sliding_m",
           lock.locked ? nlohmann::json(rounded(lock.sliding_after * metres, 10000.0)) : nlohmann::json()}};
}

nlohmann::json describe(const std::string& file, const anim::Model& model,
                        const std::vector<std::string>& warnings) {
  nlohmann::json out;
  out["file"] = file;
  std::size_t vertices = 0;
  std::size_t triangles = 0;
  const float metres = anim::metres_per_unit(anim::model_bounds(model));
  out["meshes"] = nlohmann::json::array();
  for (const anim::Mesh& mesh : model.meshes) {
    std::size_t mesh_vertices = 0;
    std::size_t mesh_triangles = 0;
    nlohmann::json primitives = nlohmann::json::array();
    for (const anim::Primitive& primitive : mesh.primitives) {
      mesh_vertices += primitive.positions.size();
      mesh_triangles += primitive.indices.size() / 3;
      // Level 0 is the full primitive; the rest are the chain build_levels() made.
      nlohmann::json levels = nlohmann::json::array();
      for (std::size_t level = 0; level <= primitive.levels.size(); ++level) {
        const std::vector<std::uint32_t>& indices = anim::level_indices(primitive, level);
        levels.push_back({{"triangles", indices.size() / 3},
                          {"vertices", anim::referenced_vertices(indices, primitive.positions.size())},
                          {"error_m", level == 0 ? 0.0f : primitive.levels[level - 1].error * metres}});
      }
      primitives.push_back({{"vertices", primitive.positions.size()}, {"levels", levels}});
    }
    vertices += mesh_vertices;
    triangles += mesh_triangles;
    out["meshes"].push_back({{"name", mesh.name},
                             {"primitives", mesh.primitives.size()},
                             {"vertices", mesh_vertices},
                             {"triangles", mesh_triangles},
                             {"levels", primitives}});
  }
  out["vertices"] = vertices;
  out["triangles"] = triangles;
  nlohmann::json names = nlohmann::json::array();
  for (const anim::RawJoint& joint : model.skeleton.joints) names.push_back(joint.name);
  out["joints"] = {{"count", model.skeleton.joints.size()}, {"names", names}};
  const Result<anim::Skeleton> skeleton = anim::build_skeleton(model.skeleton);
  if (skeleton)
    out["joints"]["root"] = skeleton->joint_names()[static_cast<std::size_t>(anim::root_joint(*skeleton))];
  out["metres_per_unit"] = metres;
  out["clips"] = nlohmann::json::array();
  for (std::size_t index = 0; index < model.clips.size(); ++index) {
    const anim::RawClip& clip = model.clips[index];
    out["clips"].push_back({{"name", clip.name},
                            {"duration", clip.duration},
                            {"frames", frame_count(clip)},
                            {"fps", clip.duration > 0.0f ? double(frame_count(clip)) / clip.duration : 0.0},
                            {"channels", clip.channels.size()},
                            {"keys", key_count(clip)},
                            {"locomotion", describe_gait(model, index, skeleton, metres)}});
  }
  auto images = [](const std::vector<anim::Image>& list) {
    nlohmann::json array = nlohmann::json::array();
    for (const anim::Image& image : list) {
      array.push_back({{"name", image.name},
                       {"width", image.width},
                       {"height", image.height},
                       {"channels", image.channels}});
    }
    return array;
  };
  out["textures"] = images(model.images);
  out["masks"] = images(model.masks);
  out["warnings"] = warnings;
  return out;
}

void print_text(const nlohmann::json& info, std::ostream& out) {
  out << info["file"].get<std::string>() << '\n';
  out << "meshes: " << info["meshes"].size() << " (" << info["vertices"] << " vertices, " << info["triangles"]
      << " triangles)\n";
  for (const auto& mesh : info["meshes"]) {
    out << "  " << mesh["name"].get<std::string>() << ": " << mesh["vertices"] << " vertices, "
        << mesh["triangles"] << " triangles, " << mesh["primitives"] << " primitive(s)\n";
    std::size_t index = 0;
    for (const auto& primitive : mesh["levels"]) {
      out << "    primitive " << index++ << " levels:";
      for (const auto& level : primitive["levels"]) {
        char error[32];
        std::snprintf(error, sizeof error, "%.4g", level["error_m"].get<double>());
        out << ' ' << level["triangles"] << " tris/" << level["vertices"] << " verts/" << error << " m";
        if (&level != &primitive["levels"].back()) out << ',';
      }
      out << '\n';
    }
  }
  out << "joints: " << info["joints"]["count"];
  if (info["joints"].contains("root")) out << " (root " << info["joints"]["root"].get<std::string>() << ")";
  out << '\n';
  std::size_t column = 0;  // names wrap at 100 columns
  for (const auto& name : info["joints"]["names"]) {
    const auto& text = name.get_ref<const std::string&>();
    if (column > 0 && column + 1 + text.size() > 100) {
      out << '\n';
      column = 0;
    }
    out << (column == 0 ? "  " : " ") << text;
    column += (column == 0 ? 2 : 1) + text.size();
  }
  if (column > 0) out << '\n';
  out << "units: " << (info["metres_per_unit"].get<double>() == 1.0 ? "metres" : "centimetres")
      << " (from the model's size)\n";
  out << "clips: " << info["clips"].size() << '\n';
  for (const auto& clip : info["clips"]) {
    char duration[32];
    std::snprintf(duration, sizeof duration, "%.3f", clip["duration"].get<double>());
    out << "  " << clip["name"].get<std::string>() << ": " << duration << " s, " << clip["frames"]
        << " frames at " << std::lround(clip["fps"].get<double>()) << " fps, " << clip["channels"]
        << " channels, " << clip["keys"] << " keys\n";
    const nlohmann::json& gait = clip["locomotion"];
    if (gait.contains("error")) {
      out << "    locomotion: " << gait["error"].get<std::string>() << '\n';
      continue;
    }
    char figures[96];
    std::snprintf(figures, sizeof figures, "%.3f m/s, stride %.3f m, ground %.3f m",
                  gait["speed_mps"].get<double>(), gait["stride_m"].get<double>(),
                  gait["ground_m"].get<double>());
    out << "    locomotion: " << (gait["root_motion"].get<bool>() ? "root motion" : "in place")
        << (gait["moves"].get<bool>() ? "" : ", stands") << ", forward " << gait["forward"].get<std::string>()
        << ", " << figures << '\n';
    out << "    duty factors:";
    for (const auto& [foot, duty] : gait["duty_factors"].items()) {
      char value[16];
      std::snprintf(value, sizeof value, "%.3f", duty.get<double>());
      out << ' ' << foot << ' ' << value;
    }
    out << '\n';
    if (!gait["moves"].get<bool>()) continue;
    char sliding[160];
    std::snprintf(sliding, sizeof sliding, "    foot sliding per contact: %.1f cm as authored",
                  100.0 * gait["sliding_m"].get<double>());
    out << sliding;
    if (!gait["locked_sliding_m"].is_null()) {
      std::snprintf(sliding, sizeof sliding, ", %.1f cm as herd walks it (feet held on the ground)",
                    100.0 * gait["locked_sliding_m"].get<double>());
      out << sliding;
    }
    out << '\n';
  }
  for (const char* kind : {"textures", "masks"}) {
    out << kind << ": " << info[kind].size() << '\n';
    for (const auto& image : info[kind]) {
      out << "  " << image["name"].get<std::string>() << ": " << image["width"] << 'x' << image["height"]
          << ", " << image["channels"] << " channel(s)\n";
    }
  }
}

int run_info(const ParsedArgs& args, std::ostream& out, std::ostream& err) {
  if (args.positional.empty()) throw UsageError("missing FILE (a .glb or .gltf)");
  const std::string& file = args.positional[0];
  std::vector<std::string> warnings;
  auto model = anim::load_gltf(file, &warnings);
  if (!model) {
    err << "herd info: " << model.error().message << '\n';
    return 1;
  }
  anim::build_levels(*model);
  const nlohmann::json info = describe(file, *model, warnings);
  if (args.has("--json")) {
    out << info.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  } else {
    print_text(info, out);
    for (const std::string& warning : warnings) err << "herd info: warning: " << warning << '\n';
  }
  return 0;
}

constexpr OptionSpec info_options[] = {
    {"--json", "", "print the summary as JSON on stdout (warnings included)"},
};

}  // namespace

const Command& info_command() {
  static const Command command{
      "info",
      "describe a glTF model: meshes, joints, clips, textures",
      "FILE",
      "Loads FILE (.glb, or .gltf with its external or embedded buffers and images) as herd does\n"
      "and prints its meshes (vertices, triangles, and each primitive's levels of detail as herd\n"
      "builds them: triangles, vertices referenced, error in metres), joints (count, names and the\n"
      "skin's root), the units herd takes it to be in, clips (duration, frames and frame rate, keys,\n"
      "and the locomotion herd derives: root motion or in place, forward axis, speed, stride, ground\n"
      "height, each foot's duty factor, and how far the feet slide in contact, as authored and with\n"
      "herd's foot locking), textures and masks (size, channels). Problems that leave a usable\n"
      "model are printed as warnings; an unusable file is one error line and exit status 1.",
      info_options,
      1,
      &run_info,
  };
  return command;
}

}  // namespace herd::cli
