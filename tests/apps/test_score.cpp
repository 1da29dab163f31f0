// `graspga score` on the simulator's reference configurations (reference-facts section 3):
// the Barrett rebuilt from those figures must reproduce the simulator's energy on its
// closed 128-segment mesh of a capped 70 x 120 mm cylinder, with each pose collision-free.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "graspga/core/mesh.hpp"
#include "graspga/perception/io.hpp"
#include "test_support.hpp"

namespace graspga {
namespace {

/// The simulator's test object: radius 35 mm, height 120 mm, axis z, base at z = 0, 128
/// segments, closed (metres).
std::string reference_cylinder() {
  const std::string path = test::temp_dir("score_cylinder") + "/cylinder128.obj";
  std::vector<Eigen::Vector2f> profile{{0, 0}, {0.035f, 0}, {0.035f, 0.12f}, {0, 0.12f}};
  save_obj(path, make_revolution(profile, 128));
  return path;
}

struct Reference {
  const char* pose;  // x, y, z (m), qx, qy, qz, qw
  const char* dofs;  // spread, f1, f2, f3 (rad)
  double energy;     // the simulator's mean delta (mm)
  bool table;        // its fourth row has the table top at z = 0
};

const Reference kReferences[] = {
    {"0.036,0,0.060,0,-0.70710678,0,0.70710678", "0,0,0,0", 91.978, false},
    {"0.036,0,0.060,0,-0.70710678,0,0.70710678", "0,1.3,1.3,1.3", 21.479, false},
    {"0.036,0,0.060,0,-0.70710678,0,0.70710678", "0,1.48,1.48,1.48", 15.142, false},
    {"-0.0216029,0.0285335,0.0508215,0.352743,0.616683,-0.351616,0.609623", "3.14159,1.54474,1.54474,1.54474", 14.108,
     true},
    {"-0.0068914,0.0409444,0.0108180,0.519252,0.062749,0.063795,0.849924", "3.14159,1.38478,1.38478,1.38478", 16.299,
     false},
};

TEST(Score, BarrettReproducesTheSimulatorsReferenceEnergies) {
  const std::string mesh = reference_cylinder();
  for (const Reference& r : kReferences) {
    const test::ProgramRun run = test::run_graspga("score " + mesh + " --hand barrett --pose " + r.pose + " --dofs " +
                                                   r.dofs + (r.table ? " --table" : "") + " --json");
    ASSERT_EQ(run.code, 0) << run.out;
    const auto j = nlohmann::json::parse(run.out);
    EXPECT_NEAR(j["q_mm"].get<double>(), r.energy, 0.5) << r.pose << " " << r.dofs;
    EXPECT_TRUE(j["collision_free"].get<bool>()) << r.dofs << ": " << j["collision"].dump();
    EXPECT_TRUE(j["collision"]["self"].empty()) << j["collision"].dump();
    EXPECT_EQ(j["contacts"].size(), 19u);
    for (const char* k : {"collision_free", "force_closure", "epsilon", "volume", "contacts"})
      EXPECT_TRUE(j["closed_grasp"].contains(k)) << k;
  }
}

TEST(Score, RescoresAReportedPregraspAsThePlannerScoredIt) {
  // A mesh input's frame O is the file's (its box's bottom centre is the origin here), so
  // the plan's pregrasps rescore on the same file.
  const std::string mesh = reference_cylinder();
  const std::string out = test::temp_dir("score_from");
  ASSERT_EQ(test::run_graspga("plan " + mesh + " --paper --evaluations 20000 --threads 2 -q --out " + out).code, 0);
  std::ifstream in(out + "/grasps.json");
  const auto plan = nlohmann::json::parse(in);
  const test::ProgramRun run = test::run_graspga("score " + mesh + " --from " + out + "/grasps.json --index 0 --json");
  ASSERT_EQ(run.code, 0) << run.out;
  const auto j = nlohmann::json::parse(run.out);
  // The planner's field is exact near the surface; the score is exact everywhere.
  EXPECT_NEAR(j["q_mm"].get<double>(), plan["pregrasps"][0]["q_mm"].get<double>(), 0.2);
  EXPECT_TRUE(j["collision_free"].get<bool>());
  EXPECT_EQ(test::run_graspga("score " + mesh + " --from " + out + "/grasps.json --index 99").code, 2);
  EXPECT_EQ(test::run_graspga("score " + mesh + " --from " + mesh).code, 3);
}

TEST(Score, TextReportAndBadInput) {
  const std::string mesh = reference_cylinder();
  const test::ProgramRun ok = test::run_graspga("score " + mesh +
                                                " --pose 0.036,0,0.060,0,-0.70710678,0,0.70710678 "
                                                "--dofs 0,1.48,1.48,1.48");
  ASSERT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(ok.out.find("Q = 15."), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("f3_distal"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("closed grasp:"), std::string::npos) << ok.out;
  // Wrong counts, a quaternion that is not a rotation, and a missing file: clear errors.
  EXPECT_EQ(test::run_graspga("score " + mesh + " --pose 0,0,0.1,0,0,0,1 --dofs 0,0,0").code, 2);
  EXPECT_EQ(test::run_graspga("score " + mesh + " --pose 0,0,0.1,0,0,0,2 --dofs 0,0,0,0").code, 2);
  EXPECT_EQ(test::run_graspga("score " + mesh + " --pose 0,0,0.1,1,0,0 --dofs 0,0,0,0").code, 2);
  const test::ProgramRun missing = test::run_graspga("score /nonexistent.obj --pose 0,0,0.1,0,0,0,1 --dofs 0,0,0,0");
  EXPECT_EQ(missing.code, 3) << missing.out;
}

}  // namespace
}  // namespace graspga
