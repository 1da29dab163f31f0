// `graspga plan` end to end, as a user runs it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <nlohmann/json.hpp>

#include "graspga/perception/camera.hpp"
#include "graspga/perception/io.hpp"
#include "graspga/planner/hand/hand_model.hpp"
#include "graspga/planner/hand/kinematics.hpp"
#include "test_support.hpp"

namespace graspga {
namespace {

using Result = test::ProgramRun;
inline Result graspga(const std::string& args) { return test::run_graspga(args); }

nlohmann::json load(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::string sample() { return std::string(GRASPGA_SOURCE_DIR) + "/data/samples/glass/depth.png"; }

void expect_valid_grasps_json(const nlohmann::json& j, std::size_t dofs) {
  EXPECT_EQ(j["schema"], "graspga.grasps/1");
  for (const char* k :
       {"input", "hand", "status", "params", "planner", "object", "pregrasps", "timings_ms", "verification"})
    EXPECT_TRUE(j.contains(k)) << k;
  ASSERT_GE(j["pregrasps"].size(), 1u);
  for (const auto& p : j["pregrasps"]) {
    EXPECT_EQ(p["pose_camera"]["matrix"].size(), 4u);
    EXPECT_EQ(p["pose_camera"]["quaternion_xyzw"].size(), 4u);
    EXPECT_EQ(p["pose_object"]["position_m"].size(), 3u);
    EXPECT_EQ(p["dof_values"].size(), dofs);
    EXPECT_GT(p["joint_values"].size(), 0u);
    EXPECT_GT(p["contacts"].size(), 0u);
    EXPECT_TRUE(p["closed_grasp"].contains("epsilon"));
    EXPECT_TRUE(p["closed_grasp"].contains("collision_free"));
    const double q = p["q_mm"].get<double>();
    EXPECT_GT(q, 0);
  }
}

TEST(Plan, TheBundledSampleWithNothingElseGiven) {
  const std::string out = test::temp_dir("plan_sample");
  const Result r = graspga("plan " + sample() + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = load(out + "/grasps.json");
  expect_valid_grasps_json(j, 4);
  // The default budget reaches a pregrasp near the glass (the paper's 1M-evaluation runs: 14 mm;
  // docs/plan.md has the measured figures).
  EXPECT_LT(j["pregrasps"][0]["q_mm"].get<double>(), 70.0);
  for (const char* f : {"scene.ply", "overlay.png", "convergence.csv", "convergence.png"})
    EXPECT_GT(std::filesystem::file_size(out + "/" + f), 1000u) << f;
  const RgbImage plot = load_rgb_image(out + "/convergence.png");
  std::set<int> colours;
  for (const auto& p : plot.pixels) colours.insert(p[0] << 16 | p[1] << 8 | p[2]);
  EXPECT_GT(colours.size(), 5u) << "the plot is not blank";
  // Determinism: the same seed and any thread count give the same pregrasp.
  const std::string out2 = test::temp_dir("plan_sample_t1");
  ASSERT_EQ(graspga("plan " + sample() + " --threads 1 -q --out " + out2).code, 0);
  EXPECT_EQ(load(out2 + "/grasps.json")["pregrasps"][0]["genes"], j["pregrasps"][0]["genes"]);
}

TEST(Plan, OverlayLandsTheHandOnTheObject) {
  const std::string out = test::temp_dir("plan_overlay");
  ASSERT_EQ(graspga("plan " + sample() + " -q --out " + out).code, 0);
  const auto j = load(out + "/grasps.json");
  const HandModel hand = load_hand(std::string(GRASPGA_SOURCE_DIR) + "/data/hands/barrett.yaml");
  const auto& p = j["pregrasps"][0];
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = p["pose_camera"]["matrix"][r][c].get<double>();
  Eigen::VectorXd dofs(hand.dof_count());
  for (int d = 0; d < hand.dof_count(); ++d) dofs[d] = p["dof_values"][hand.dofs[d].name].get<double>();
  HandState st = make_state(hand);
  forward_kinematics(hand, Eigen::Isometry3d(M), dofs, st);
  // The ground-truth labels of the sample: the hand's contacts project onto or next to the glass.
  const CameraIntrinsics K = load_intrinsics(std::string(GRASPGA_SOURCE_DIR) + "/data/samples/glass/camera_info.yaml");
  const DepthImage labels = load_depth_image(std::string(GRASPGA_SOURCE_DIR) + "/data/samples/glass/labels.png", 1.0);
  int u0 = 10000, u1 = -1, v0 = 10000, v1 = -1;
  for (int v = 0; v < labels.height; ++v)
    for (int u = 0; u < labels.width; ++u)
      if (labels.at(u, v) == 2) {
        u0 = std::min(u0, u);
        u1 = std::max(u1, u);
        v0 = std::min(v0, v);
        v1 = std::max(v1, v);
      }
  ASSERT_GT(u1, 0);
  const int margin = 40;  // pixels: a pregrasp hovers around the object
  int inside = 0;
  for (const auto& c : st.contact_p_O) {
    const auto uv = project(K, c.cast<float>());
    ASSERT_TRUE(uv);
    inside += uv->x() > u0 - margin && uv->x() < u1 + margin && uv->y() > v0 - margin && uv->y() < v1 + margin;
  }
  EXPECT_GE(inside, static_cast<int>(st.contact_p_O.size()) / 2) << inside << " of " << st.contact_p_O.size();
  // And the overlay actually shows it: orange pixels in that box.
  const RgbImage ov = load_rgb_image(out + "/overlay.png");
  int orange = 0;
  std::set<int> shades;  // the hand's faces, shaded by their facing: many shades, not one dot colour
  for (int v = std::max(0, v0 - margin); v < std::min(ov.height, v1 + margin); ++v)
    for (int u = std::max(0, u0 - margin); u < std::min(ov.width, u1 + margin); ++u) {
      const auto& px = ov.pixels[static_cast<std::size_t>(v) * ov.width + u];
      orange += px[0] > 150 && px[1] > 90 && px[1] < 200 && px[2] < 80;
      if (px[0] > px[1] && px[1] > px[2] && px[0] - px[2] > 60 && px[2] < 80)
        shades.insert(px[0] << 16 | px[1] << 8 | px[2]);
    }
  EXPECT_GT(orange, 100);
  EXPECT_GE(shades.size(), 8u) << "the hand is drawn as shaded link silhouettes";
}

TEST(Plan, EveryHandAndPlannerAndAConfigFile) {
  const std::string dir = test::temp_dir("plan_cfg");
  std::ofstream(dir + "/cfg.yaml") << "hand: human\nevaluations: 20000\nplanner: sa\ntop: 2\n";
  Result r = graspga("plan " + sample() + " --config " + dir + "/cfg.yaml -q --out " + dir + "/h");
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = load(dir + "/h/grasps.json");
  EXPECT_EQ(j["hand"]["name"], "human");
  EXPECT_EQ(j["planner"]["name"], "sa");
  expect_valid_grasps_json(j, 20);
  // Flags override the file.
  r = graspga("plan " + sample() + " --config " + dir + "/cfg.yaml --hand parallel --planner random -q --out " + dir +
              "/p");
  ASSERT_EQ(r.code, 0) << r.out;
  j = load(dir + "/p/grasps.json");
  EXPECT_EQ(j["hand"]["name"], "parallel");
  EXPECT_EQ(j["planner"]["name"], "random");
  // --print-config shows the values in force with their units.
  r = graspga("plan " + sample() + " --config " + dir + "/cfg.yaml --print-config");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("hand: \"human\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("voxel: \"0.005\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" m (0 = off)"), std::string::npos);
  // What --print-config prints reads back with --config, unchanged.
  std::ofstream(dir + "/printed.yaml") << r.out;
  const Result again = graspga("plan " + sample() + " --config " + dir + "/printed.yaml --print-config");
  ASSERT_EQ(again.code, 0) << again.out;
  auto strip_default_marks = [](std::string t) {  // read back, every option counts as given
    for (std::size_t p; (p = t.find(" (default)")) != std::string::npos;) t.erase(p, 10);
    return t;
  };
  EXPECT_EQ(strip_default_marks(again.out), strip_default_marks(r.out));
  // And so does the segmenter's.
  const Result seg =
      graspga("segment " + sample() + " --config " + dir + "/seg.yaml --out " + dir + "/s --print-config");
  EXPECT_EQ(seg.code, 3) << seg.out;  // a missing config file is bad input
  const Result folder = graspga("segment " + sample() + " --config " + dir + " --out " + dir + "/s --print-config");
  EXPECT_EQ(folder.code, 3) << folder.out;  // so is a folder (was an internal error, exit 1)
  EXPECT_NE(folder.out.find("found a directory"), std::string::npos) << folder.out;
  std::ofstream(dir + "/seg.yaml") << "voxel: 0.004\n";
  const Result seg2 =
      graspga("segment " + sample() + " --config " + dir + "/seg.yaml --out " + dir + "/s --print-config");
  ASSERT_EQ(seg2.code, 0) << seg2.out;
  EXPECT_NE(seg2.out.find("voxel: \"0.004\""), std::string::npos) << seg2.out;
}

TEST(Plan, NoPregraspSaysWhyWithItsOwnExitCode) {
  const std::string out = test::temp_dir("plan_none");
  const Result r = graspga("plan " + sample() + " --evaluations 300 --max-q 20 --out " + out);
  EXPECT_EQ(r.code, 8) << r.out;
  EXPECT_NE(r.out.find("budget"), std::string::npos) << r.out;
  const auto j = load(out + "/grasps.json");
  EXPECT_EQ(j["pregrasps"].size(), 0u);
  EXPECT_GT(j["diagnosis"].size(), 0u);
  EXPECT_EQ(graspga("plan " + sample() + " --hand octopus --out " + out).code, 2);
  EXPECT_EQ(graspga("plan " + sample() + " --rank-by beauty --out " + out).code, 2);
  // Values out of their range, NaN, or negative where a count is asked: usage errors that
  // name the option, before any work (they used to be accepted, wrapped or internal errors).
  for (const char* bad :
       {"--friction nan", "--seed -1", "--population 100000000", "--evaluations -5", "--clearance inf"}) {
    const Result b = graspga("plan " + sample() + " " + bad + " -q --out " + out);
    EXPECT_EQ(b.code, 2) << bad << ": " << b.out;
    const std::string name = std::string(bad).substr(0, std::string(bad).find(' '));
    EXPECT_NE(b.out.find(name), std::string::npos) << bad << ": " << b.out;
  }
}

TEST(Plan, SeveralViewsWithTheirPosesFileOrTrajectory) {
  const std::string d = test::temp_dir("plan_mv");
  ASSERT_EQ(std::system((test::bin("graspga-make-scenes") + " --out " + d +
                         " --objects glass --views-per-scene 2 --no-pcd > /dev/null")
                            .c_str()),
            0);
  const std::string v0 = d + "/glass_mv2/view_0/depth.png", v1 = d + "/glass_mv2/view_1/depth.png";
  // The poses beside the images (pose.yaml), and the same poses as a TUM trajectory.
  auto r = graspga("plan " + v0 + " " + v1 + " --out " + d + "/a --evaluations 20000 --threads 1 --seed 2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("2 views fused"), std::string::npos) << r.out;
  r = graspga("plan " + v0 + " " + v1 + " --poses " + d + "/glass_mv2/trajectory.txt --out " + d +
              "/b --evaluations 20000 --threads 1 --seed 2 -q");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto a = load(d + "/a/grasps.json"), b = load(d + "/b/grasps.json");
  expect_valid_grasps_json(a, 4);
  const auto& mv = a["input"]["multi_view"];
  ASSERT_EQ(mv["views"].size(), 2u);
  EXPECT_TRUE(mv["views"][1]["refined"].get<bool>());
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      EXPECT_NEAR(mv["views"][1]["X_FC"][i][j].get<double>(),
                  b["input"]["multi_view"]["views"][1]["X_FC"][i][j].get<double>(), 1e-4);  // 9 digits in the file
  for (int i = 0; i < 3; ++i)  // the same grasp (the two files differ in their last digits)
    EXPECT_NEAR(a["pregrasps"][0]["pose_camera"]["position_m"][i].get<double>(),
                b["pregrasps"][0]["pose_camera"]["position_m"][i].get<double>(), 1e-4);
  // Every pose also in the views' world: X_WF * pose_camera.
  Eigen::Matrix4d X_WF, cam, world;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      X_WF(i, j) = mv["X_WF"][i][j].get<double>();
      cam(i, j) = a["pregrasps"][0]["pose_camera"]["matrix"][i][j].get<double>();
      world(i, j) = a["pregrasps"][0]["pose_world"]["matrix"][i][j].get<double>();
    }
  EXPECT_TRUE((X_WF * cam).isApprox(world, 1e-9));
  // The output frame is the first camera's: the target's centroid in it is in front of it.
  EXPECT_GT(a["object"]["X_CO"]["position_m"][2].get<double>(), 0.5);

  // --frame world: the same plan with every pose in W only: X_WF times the camera run's.
  r = graspga("plan " + v0 + " " + v1 + " --frame world --out " + d + "/w --evaluations 20000 --threads 1 --seed 2 -q");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto w = load(d + "/w/grasps.json");
  EXPECT_EQ(w["frames"]["output"].get<std::string>().rfind("world", 0), 0u);
  EXPECT_FALSE(w["object"].contains("X_CO"));
  EXPECT_FALSE(w.contains("table_plane_C"));
  EXPECT_FALSE(w["pregrasps"][0].contains("pose_camera"));
  EXPECT_FALSE(w["pregrasps"][0]["execution"].contains("start_pose_camera"));
  Eigen::Matrix4d in_w;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) in_w(i, j) = w["pregrasps"][0]["pose_world"]["matrix"][i][j].get<double>();
  EXPECT_TRUE(in_w.isApprox(world, 1e-9));  // the camera run's *_world pose
  Eigen::Matrix4d X_WO, X_CO;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      X_WO(i, j) = w["object"]["X_WO"]["matrix"][i][j].get<double>();
      X_CO(i, j) = a["object"]["X_CO"]["matrix"][i][j].get<double>();
    }
  EXPECT_TRUE((X_WF * X_CO).isApprox(X_WO, 1e-9));
  // The table: the camera run's plane moved into W (its normal, and a point of it).
  const auto& pc = a["table_plane_C"];
  const auto& pw = w["table_plane_W"];
  const Eigen::Vector3d n_C(pc[0].get<double>(), pc[1].get<double>(), pc[2].get<double>());
  const Eigen::Vector3d n_W(pw[0].get<double>(), pw[1].get<double>(), pw[2].get<double>());
  const Eigen::Matrix3d R_WF = X_WF.topLeftCorner<3, 3>();
  const Eigen::Vector3d on_W = R_WF * (-pc[3].get<double>() * n_C) + X_WF.topRightCorner<3, 1>();
  EXPECT_TRUE((R_WF * n_C).isApprox(n_W, 1e-9));
  EXPECT_NEAR(n_W.dot(on_W) + pw[3].get<double>(), 0.0, 1e-6);  // X_WF: 9 digits in the file
  EXPECT_GT(n_W.z(), 0.99);  // the generator's table is level in W (up to the given poses' error)
  // Only several views have a world.
  r = graspga("plan " + v0 + " --frame world --out " + d + "/w1 -q");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--frame world needs several views"), std::string::npos) << r.out;
  std::filesystem::remove_all(d);
}

TEST(Evaluate, RunsOnASmallSceneSetAndWritesItsTables) {
  const std::string out = test::temp_dir("evaluate");
  const Result r = graspga(
      "evaluate --objects glass,toothpaste --poses 1 --views 1 --evaluations 20000 "
      "--configs paper,opposition:epsilon --pictures -q --out " +
      out);
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream csv(out + "/results.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 1 + 2 * 2);  // header + objects x configs
  EXPECT_NE(r.out.find("opposition:epsilon"), std::string::npos);
  std::ifstream summary(out + "/summary.md");
  const std::string md((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("| barrett | opposition:epsilon | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| barrett | paper | 2 |"), std::string::npos) << md;
  int pictures = 0;
  for (const auto& e : std::filesystem::directory_iterator(out + "/pictures"))
    pictures += e.path().extension() == ".png";
  EXPECT_EQ(pictures, 4);
  EXPECT_EQ(graspga("evaluate --configs q:beauty --out " + out).code, 2);
  EXPECT_EQ(graspga("evaluate --configs sideways --out " + out).code, 2);
}

TEST(Plan, PaperPresetAndOtherObjectives) {
  const std::string out = test::temp_dir("plan_paper");
  ASSERT_EQ(graspga("plan " + sample() + " --paper -q --out " + out).code, 0);
  auto j = load(out + "/grasps.json");
  // Every field where PlannerParams::paper() differs from the defaults, as the echo shows it
  // (the CLI's names and units: --config reads it back).
  const auto& e = j["params"];
  EXPECT_EQ(e["search"]["objective"], "q");
  EXPECT_EQ(e["ranking"]["rank-by"], "q");
  EXPECT_EQ(e["problem"]["space"], "paper");
  EXPECT_EQ(e["problem"]["clearance"].get<double>(), 1.0);  // mm
  EXPECT_EQ(e["search"]["restarts"], 1);
  EXPECT_EQ(e["refinement"]["refine"], 0);                          // the paper's grasps are the search's, unrefined
  EXPECT_EQ(e["escalation"]["escalate-below"].get<double>(), 0.0);  // nor escalated
  EXPECT_EQ(e["execution"]["standoff"].get<double>(), 0.0);
  EXPECT_EQ(e["hand"], "barrett");
  EXPECT_EQ(j["status"], "ranked_by_q");
  // Ranked by Q, and closed where the search left it (no approach).
  const auto& p = j["pregrasps"];
  for (std::size_t k = 1; k < p.size(); ++k) EXPECT_LE(p[k - 1]["q_mm"].get<double>(), p[k]["q_mm"].get<double>());
  for (const auto& g : p) EXPECT_EQ(g["execution"]["approach_travelled_m"].get<double>(), 0.0);
  // An explicit option still wins over the preset.
  ASSERT_EQ(graspga("plan " + sample() + " --paper --objective opposition --evaluations 20000 -q --out " + out).code,
            0);
  j = load(out + "/grasps.json");
  EXPECT_EQ(j["params"]["search"]["objective"], "opposition");
  EXPECT_EQ(j["params"]["problem"]["space"], "paper");
  EXPECT_EQ(graspga("plan " + sample() + " --objective beauty --out " + out).code, 2);
  // The echo reads back: the same plan again from its own grasps.json (timings aside).
  const std::string again = test::temp_dir("plan_paper_again");
  ASSERT_EQ(graspga("plan " + sample() + " --config " + out + "/grasps.json -q --out " + again).code, 0);
  auto k = load(again + "/grasps.json");
  for (auto* x : {&j, &k}) x->erase("timings_ms");
  EXPECT_EQ(j["params"], k["params"]);
  EXPECT_EQ(j["pregrasps"], k["pregrasps"]);
}

TEST(Plan, WarningsArePrintedAndWritten) {
  // The bundled mixed sample's saucer (object 0) at a friction of 0.2 (glass or metal on
  // metal): without the escalation none of its grasps holds on the model
  // (tests/planner/test_plan.cpp has the library's side).
  const std::string mixed = std::string(GRASPGA_SOURCE_DIR) + "/data/samples/mixed/depth.png";
  const std::string out = test::temp_dir("plan_warn");
  const Result r = graspga("plan " + mixed + " --object 0 --escalate-below 0 --friction 0.2 --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;  // grasps were found: not an error
  const auto j = load(out + "/grasps.json");
  EXPECT_EQ(j["status"], "none_hold");
  ASSERT_TRUE(j.contains("warnings"));
  const std::string w = j["warnings"][0];
  EXPECT_NE(w.find("none of the 5 grasps holds on the model"), std::string::npos) << w;
  EXPECT_NE(r.out.find("warning: " + w), std::string::npos) << r.out;
}

TEST(Hands, ListsDofsWithHowTheyClose) {
  const Result b = graspga("hands barrett");
  ASSERT_EQ(b.code, 0) << b.out;
  EXPECT_NE(b.out.find("dof f1_flex"), std::string::npos) << b.out;
  EXPECT_NE(b.out.find("closes up, compliant"), std::string::npos) << b.out;  // the break-away clutch
  const Result h = graspga("hands human");
  ASSERT_EQ(h.code, 0) << h.out;
  EXPECT_EQ(h.out.find("compliant"), std::string::npos) << h.out;
}

}  // namespace
}  // namespace graspga
