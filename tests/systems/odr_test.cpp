// Every public header of herd::systems compiles on its own and together.
#include "herd/systems/animation_system.hpp"
#include "herd/systems/components.hpp"
#include "herd/systems/horse_roll.hpp"
#include "herd/systems/horse_roller.hpp"
#include "herd/systems/lod_job.hpp"
#include "herd/systems/movement_system.hpp"
#include "herd/systems/parameter.hpp"
#include "herd/systems/random.hpp"
#include "herd/systems/recipe.hpp"
#include "herd/systems/recycle_system.hpp"
#include "herd/systems/render_system.hpp"
#include "herd/systems/scene_config.hpp"
#include "herd/systems/simulation.hpp"
#include "herd/systems/skin_system.hpp"
#include "herd/systems/variation_system.hpp"

#include <gtest/gtest.h>

TEST(SystemsHeaders, IncludeTogether) { EXPECT_EQ(herd::systems::recipe_version, 1); }
