#include "herd/anim/skinning_palette_job.hpp"

namespace herd::anim {

bool SkinningPaletteJob::validate() const {
  return model.size() == inverse_binds.size() && output.size() == model.size();
}

bool SkinningPaletteJob::run() const {
  if (!validate()) return false;
  for (std::size_t i = 0; i < model.size(); ++i) output[i] = model[i] * inverse_binds[i];
  return true;
}

}  // namespace herd::anim
