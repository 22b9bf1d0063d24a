#pragma once
// Every `herd` subcommand, one function per command_NAME.cpp.

#include "cli.hpp"

namespace herd::cli {
/// `herd horse`: writes the built-in horse as GLB.
const Command& horse_command();
/// `herd info FILE`: meshes, joints, clips and textures of a glTF model.
const Command& info_command();
}  // namespace herd::cli
