#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../anim/gltf_test_support.hpp"
#include "herd/anim/gltf.hpp"
#include "run_herd.hpp"

namespace herd::cli {
namespace {

TEST(HerdInfo, JsonOfAFileNameThatIsNotUtf8) {
  // A Latin-1 "é" in the name used to end in the JSON library's message and no file name.
  anim::test::ScratchDir dir;
  const auto path = dir / "caf\xe9.glb";
  ASSERT_TRUE(anim::save_glb(anim::test::two_joint_quad(), path).has_value());
  const auto outcome = test_support::run_herd({"info", "--json", path.string()});
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  const auto report = nlohmann::json::parse(outcome.out);
  EXPECT_EQ(report["file"].get<std::string>(), (dir / "caf\xef\xbf\xbd.glb").string());
  EXPECT_EQ(report["joints"]["count"], 2);
}

}  // namespace
}  // namespace herd::cli
