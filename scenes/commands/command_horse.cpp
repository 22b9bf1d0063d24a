// `herd horse --out FILE.glb`: writes the built-in horse (mesh, rig, coat, masks, walk) as GLB.
#include <array>
#include <filesystem>
#include <ostream>
#include <string>
#include <system_error>

#include "commands.hpp"
#include "herd/anim/gltf.hpp"
#include "herd/anim/horse.hpp"
#include "output_file.hpp"

namespace herd::cli {

namespace {

constexpr std::array<OptionSpec, 1> options = {{
    {"--out", "FILE.glb", "where to write the horse (required)"},
}};

int run_horse(const ParsedArgs& args, std::ostream& out, std::ostream& err) {
  const std::filesystem::path target = args.required("--out");
  if (target.empty() || target.filename().empty()) throw UsageError("--out: expected a file name");
  std::filesystem::path partial = target;
  partial += ".partial";
  // A device or FIFO at --out is never replaced by a regular file (rename would).
  for (const auto& path : {target, partial}) {
    if (Status ok = scenes::check_output_file(path); !ok) {
      err << "herd horse: " << ok.error().message << '\n';
      return 1;
    }
  }
  const anim::Model horse = anim::build_horse();

  // Written beside the target and renamed over it, so a failed run never leaves half a file.
  const Status saved = anim::save_glb(horse, partial);
  if (!saved) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    // Report the file the user asked for, not the temporary name.
    std::string message = saved.error().message;
    const std::string temporary = partial.string();
    for (std::size_t at = message.find(temporary); at != std::string::npos;
         at = message.find(temporary, at + target.string().size()))
      message.replace(at, temporary.size(), target.string());
    err << "herd horse: " << message << '\n';
    return 1;
  }
  std::error_code renamed;
  std::filesystem::rename(partial, target, renamed);
  if (renamed) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    err << "herd horse: " << target.string() << ": cannot write: " << renamed.message() << '\n';
    return 1;
  }
  std::size_t vertices = 0;
  std::size_t triangles = 0;
  for (const anim::Mesh& mesh : horse.meshes) {
    for (const anim::Primitive& primitive : mesh.primitives) {
      vertices += primitive.positions.size();
      triangles += primitive.indices.size() / 3;
    }
  }
  out << "herd horse: wrote " << target.string() << " (" << vertices << " vertices, " << triangles
      << " triangles, " << horse.skeleton.joints.size() << " joints, " << horse.clips.size() << " clip, "
      << horse.images.size() << " texture, " << horse.masks.size() << " masks)\n";
  return 0;
}

}  // namespace

const Command& horse_command() {
  static const Command command{
      "horse",
      "write the built-in horse asset as GLB",
      "",
      "Builds the procedural horse (48-joint rig, skinned mesh with a UV atlas, 1024x1024 base coat\n"
      "texture, the coat, mane_tail and forehead masks, and the 130-frame walk) and writes it as one\n"
      "self-contained GLB. The file appears only once it is complete.",
      options,
      0,
      run_horse,
  };
  return command;
}

}  // namespace herd::cli
