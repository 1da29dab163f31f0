#include <gtest/gtest.h>

#include <fstream>

#include "graspga/perception/io.hpp"
#include "graspga/evaluation/scenegen.hpp"
#include "test_support.hpp"

namespace graspga {
namespace {

TEST(SceneGen, SameSeedSameImages) {
  const auto a = test::generate({"glass"}, {}, 9);
  const auto b = test::generate({"glass"}, {}, 9);
  const auto c = test::generate({"glass"}, {}, 10);
  EXPECT_EQ(a.render.depth.depth_m, b.render.depth.depth_m);
  EXPECT_NE(a.render.depth.depth_m, c.render.depth.depth_m);
}

TEST(SceneGen, SensorEffectsAreRealistic) {
  const auto g = test::generate({"bottle"}, {}, 2);
  const auto& ideal = g.render.ideal_depth.depth_m;
  const auto& noisy = g.render.depth.depth_m;
  std::size_t valid = 0, dropped = 0;
  double err2 = 0;
  for (std::size_t i = 0; i < ideal.size(); ++i) {
    if (!(ideal[i] > 0)) continue;
    ++valid;
    if (!(noisy[i] > 0)) {
      ++dropped;
      continue;
    }
    err2 += double(noisy[i] - ideal[i]) * (noisy[i] - ideal[i]);
    // millimetre quantisation
    EXPECT_NEAR(noisy[i] * 1000.0, std::round(noisy[i] * 1000.0), 1e-3);
  }
  const double rms = std::sqrt(err2 / double(valid - dropped));
  EXPECT_GT(rms, 0.0008);  // noise of a Kinect-class sensor at about 1 m: 1 to 4 mm
  EXPECT_LT(rms, 0.006);
  EXPECT_GT(dropped, valid / 1000);
  EXPECT_LT(dropped, valid / 10);
  // Labels: the object is visible and labelled 2.
  EXPECT_GT(std::count(g.render.labels.begin(), g.render.labels.end(), 2), 2000);
}

TEST(SceneGen, BundledSampleMatchesTheGenerator) {
  // data/samples/glass was written by: graspga-make-scenes --out data/samples --objects glass --no-pcd
  const std::string dir = std::string(GRASPGA_SOURCE_DIR) + "/data/samples/glass";
  GRASPGA_REQUIRE_FILE(dir + "/depth.png");
  const auto spec = scenegen::make_tabletop_scene({"glass"}, scenegen::sample_view(1, 0), scenegen::scene_seed(1, 0));
  const auto r = scenegen::render(spec);
  const DepthImage shipped = load_depth_image(dir + "/depth.png");
  ASSERT_EQ(shipped.depth_m.size(), r.depth.depth_m.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < shipped.depth_m.size(); ++i)
    differ += std::abs(shipped.depth_m[i] - r.depth.depth_m[i]) > 1e-6f;
  EXPECT_EQ(differ, 0u) << "regenerate data/samples with scripts/make-samples.sh";
}

}  // namespace
}  // namespace graspga
