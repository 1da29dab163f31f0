#pragma once
// `graspga score OBJECT --hand H --pose ... --dofs ...`: score one given grasp on an object.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "graspga/planner/plan/params.hpp"

namespace graspga::app {

struct ScoreOptions {
  std::string object;
  std::string hand = "barrett";
  std::vector<double> pose;  // x, y, z (m), qx, qy, qz, qw (the order of grasps.json's quaternion_xyzw)
  std::vector<double> dofs;  // radians (or metres for prismatic DOFs)
  std::string from;          // grasps.json
  int index = 0;
  bool table = false;
  bool json = false;
  bool points = false;
  ProblemParams problem;  // its friction (--friction), the planner's default
  RankingParams ranking;  // its cone (--cone-edges), the planner's default
  std::string picture;  // PNG: the hand at the pose and closed, on the object
};

void add_score_command(CLI::App& app, ScoreOptions& o);
int run_score(const ScoreOptions& o);

}  // namespace graspga::app
