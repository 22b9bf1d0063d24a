#pragma once
// Every `herd` subcommand, one function per command_NAME.cpp.

#include "cli.hpp"

namespace herd::cli {
/// `herd horse`: writes the built-in horse as GLB.
const Command& horse_command();
/// `herd info FILE`: meshes, joints, clips and textures of a glTF model.
const Command& info_command();
/// `herd vary --count N --out DIR`: N horse variations as PNG coats, GLBs and a report.
const Command& vary_command();
/// `herd parade`: the endless parade (window or headless; frames and stats.json with --out).
const Command& parade_command();
/// `herd soak --seconds T`: memory over time with variations off and on; CSV, PNG, JSON, verdict.
const Command& soak_command();
/// `herd studio`: the tuning demos and the recipe workbench on one horse, live or from a script.
const Command& studio_command();
}  // namespace herd::cli
