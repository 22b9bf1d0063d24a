// Fuzz target: a glTF or GLB model from bytes, through anim::load_gltf (tinygltf, the image
// callback, libpng and OpenImageIO behind it) and on into its levels of detail (as `herd info`
// and the parade build them) and the runtime skeleton and clips. Every
// input must give a model or one error line naming the file; anything else stops the run.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string>
#include <vector>

#include "herd/anim/clip.hpp"
#include "herd/anim/gltf.hpp"
#include "herd/anim/levels.hpp"
#include "herd/anim/skeleton.hpp"

namespace {

void expect_one_line(const std::string& message) {
  if (message.rfind("fuzz.glb: ", 0) != 0 || message.find('\n') != std::string::npos) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> warnings;
  auto model = herd::anim::load_gltf(std::span<const std::uint8_t>(data, size), "fuzz.glb", &warnings);
  for (const std::string& warning : warnings) expect_one_line(warning);
  if (!model) {
    expect_one_line(model.error().message);
    return 0;
  }
  herd::anim::build_levels(*model);
  auto skeleton = herd::anim::build_skeleton(model->skeleton);
  if (!skeleton) return 0;
  for (const herd::anim::RawClip& raw : model->clips) (void)herd::anim::build_clip(raw, *skeleton);
  return 0;
}
