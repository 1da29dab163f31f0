#include "score_command.hpp"

#include <cmath>
#include <fstream>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "graspga/pipeline/exit_codes.hpp"
#include "param_binding.hpp"
#include "graspga/core/error.hpp"
#include "graspga/evaluation/scenegen.hpp"
#include "graspga/perception/input.hpp"
#include "graspga/perception/io.hpp"
#include "graspga/planner/hand/hand_mesh.hpp"
#include "graspga/planner/grasp/score.hpp"
#include "graspga/planner/hand/hand_model.hpp"
#include "graspga/reconstruction/object_model.hpp"

namespace graspga::app {
using json = nlohmann::json;

void add_score_command(CLI::App& app, ScoreOptions& o) {
  auto* cmd =
      app.add_subcommand("score",
                         "score one given grasp on an object: Q (mm) with every virtual contact's distance and angle, "
                         "collisions (FCL), and the grasp it closes into with its epsilon and volume");
  cmd->add_option("OBJECT", o.object,
                  "the object in its own frame, metres: a mesh (.obj .ply .stl; Q to its surface) or a cloud "
                  "(.pcd .ply; Q to its points, collisions against its convex hull)")
      ->required();
  cmd->add_option("--hand", o.hand, "hand name or sidecar path")->capture_default_str();
  cmd->add_option("--pose", o.pose,
                  "the hand's base (palm) frame in the object's frame: X,Y,Z (metres),QX,QY,QZ,QW (unit quaternion, "
                  "grasps.json's order)")
      ->delimiter(',')
      ->expected(7);
  cmd->add_option("--dofs", o.dofs, "DOF values in the hand's DOF order (`graspga hands H`), radians")->delimiter(',');
  cmd->add_option("--from", o.from,
                  "take pose and DOFs from a grasps.json (its pose_object and dof_values; the OBJECT must be in "
                  "that plan's object frame O)");
  cmd->add_option("--index", o.index, "with --from: which reported pregrasp (0 = the best)")->capture_default_str();
  cmd->add_flag("--table", o.table, "a table fills z <= 0 of the object's frame (an obstacle)");
  cmd->add_flag("--points", o.points,
                "Q to the object's points (a mesh sampled at 6000 points) instead of its surface");
  // The closed grasp's wrench space, as the planner's (its fields and defaults, written once).
  CliBinder problem(*cmd, {"space", "q-to", "clearance"});
  visit(problem, o.problem);
  CliBinder ranking(*cmd, {"rank-by"});
  visit(ranking, o.ranking);
  cmd->add_option("--picture", o.picture,
                  "also write a PNG: the object (blue) with the hand at the pose (orange, left) and closed (green, "
                  "right)");
  cmd->add_flag("--json", o.json, "print one JSON object (the fields of grasps.json; docs/cli.md)");
}

namespace {

json pose_of(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return {{"position_m", {X.translation().x(), X.translation().y(), X.translation().z()}},
          {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

/// Pose and DOFs from a plan's grasps.json: pregrasps[index].pose_object and dof_values.
void read_from_plan(const ScoreOptions& o, const HandModel& hand, Eigen::Isometry3d& X_OB, Eigen::VectorXd& dofs) {
  std::ifstream in(o.from);
  if (!in) throw Error(ErrorKind::kBadInput, o.from + ": cannot open");
  json j;
  try {
    j = json::parse(in);
    const auto& list = j.at("pregrasps");
    if (o.index < 0 || o.index >= static_cast<int>(list.size()))
      throw Error(ErrorKind::kUsage, o.from + ": --index " + std::to_string(o.index) + " but the plan reports " +
                                         std::to_string(list.size()) + " pregrasp(s)");
    const auto& g = list.at(static_cast<std::size_t>(o.index));
    const auto& m = g.at("pose_object").at("matrix");
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) M(r, c) = m.at(static_cast<std::size_t>(r)).at(static_cast<std::size_t>(c));
    X_OB.matrix() = M;
    dofs.resize(hand.dof_count());
    for (int d = 0; d < hand.dof_count(); ++d)
      dofs[d] = g.at("dof_values").at(hand.dofs[static_cast<std::size_t>(d)].name).get<double>();
  } catch (const json::exception& e) {
    throw Error(ErrorKind::kBadInput, o.from + ": not a graspga.grasps/1 file for hand '" + hand.name +
                                          "' (expected pregrasps[" + std::to_string(o.index) +
                                          "].pose_object.matrix and dof_values): " + e.what());
  }
}

/// Two panels side by side: the hand at the given pose, and closed; seen from the front left.
void write_picture(const std::string& path, const HandModel& hand, const GraspProblem& problem,
                   const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& dofs, const GraspScore& s, bool table) {
  const ObjectGeometry& obj = problem.object();
  scenegen::SceneObject object{"object", obj.mesh_O, Eigen::Isometry3f::Identity(), {110, 160, 225}};
  const Eigen::Vector3f target = obj.centre_O.cast<float>();
  const float distance = std::max(0.45f, 5.f * static_cast<float>(obj.radius_m));
  const CameraIntrinsics K = scenegen::centred_intrinsics(480, 480, 600);
  auto panel = [&](const HandState& st, const Rgb8& colour) {
    scenegen::SceneObject h{"hand", hand_mesh(hand, st), Eigen::Isometry3f::Identity(), colour};
    return scenegen::render_still({object, h}, target, distance, K, table ? 4 * distance : 0.f);
  };
  HandState st = make_state(hand);
  forward_kinematics(hand, X_OB, dofs, st);
  const RgbImage a = panel(st, {240, 150, 40});
  const RgbImage b = panel(s.closed.state, {60, 190, 90});
  save_rgb_png(path, side_by_side(a, b));
}

}  // namespace

int run_score(const ScoreOptions& o) {
  const HandModel hand = load_hand(find_hand(o.hand));
  Eigen::Isometry3d X_OB = Eigen::Isometry3d::Identity();
  Eigen::VectorXd dofs;
  if (!o.from.empty()) {
    if (!o.pose.empty() || !o.dofs.empty()) throw Error(ErrorKind::kUsage, "--from excludes --pose and --dofs");
    read_from_plan(o, hand, X_OB, dofs);
  } else {
    if (o.pose.size() != 7) throw Error(ErrorKind::kUsage, "--pose X,Y,Z,QX,QY,QZ,QW is required (or --from)");
    if (static_cast<int>(o.dofs.size()) != hand.dof_count()) {
      std::string names;
      for (const auto& d : hand.dofs) names += (names.empty() ? "" : ",") + d.name;
      throw Error(ErrorKind::kUsage, "--dofs: hand '" + hand.name + "' has " + std::to_string(hand.dof_count()) +
                                         " DOFs (" + names + "), got " + std::to_string(o.dofs.size()) + " values");
    }
    for (double v : o.pose)
      if (!std::isfinite(v)) throw Error(ErrorKind::kUsage, "--pose: values must be finite numbers");
    Eigen::Quaterniond q(o.pose[6], o.pose[3], o.pose[4], o.pose[5]);  // w, x, y, z
    if (std::abs(q.norm() - 1.0) > 1e-3)
      throw Error(ErrorKind::kUsage,
                  "--pose: the quaternion (x, y, z, w) must have unit norm, got " + std::to_string(q.norm()));
    X_OB.linear() = q.normalized().toRotationMatrix();
    X_OB.translation() = Eigen::Vector3d(o.pose[0], o.pose[1], o.pose[2]);
    dofs = Eigen::Map<const Eigen::VectorXd>(o.dofs.data(), static_cast<Eigen::Index>(o.dofs.size()));
    for (double v : o.dofs)
      if (!std::isfinite(v)) throw Error(ErrorKind::kUsage, "--dofs: values must be finite numbers");
  }
  // The object in its own frame (O = the file's frame): a mesh as given, a cloud with its hull.
  InputSpec spec;
  spec.path = o.object;
  const LoadedInput input = load_input(spec);
  ObjectModel model;
  if (input.kind == InputKind::kMesh) {
    model = build_mesh_model(input.mesh);
  } else {
    std::vector<Eigen::Vector3f> pts;
    for (const auto& p : input.cloud.points)
      if (p.allFinite()) pts.push_back(p);
    ReconstructionParams rp;
    rp.completion = CompletionMethod::kNone;
    model = build_object_alone(pts, rp);
  }
  ObjectGeometry geometry = make_object_geometry(model.points_C, model.mesh_C);
  geometry.has_table = o.table;
  ProblemParams pp;
  pp.clearance_m = kGridClearanceM;
  pp.q_to = o.points || input.kind != InputKind::kMesh ? QTarget::kPoints : QTarget::kSurface;
  pp.friction = o.problem.friction;
  const GraspProblem problem(hand, std::move(geometry), pp);
  const GraspScore s = score_grasp(problem, X_OB, dofs, WrenchQualityParams{o.problem.friction, o.ranking.cone_edges});
  const bool free = !s.collision.object && !s.collision.table;
  if (!o.picture.empty()) {
    std::error_code ec;
    for (const std::string& in : {o.object, o.from, o.hand})
      if (!in.empty() && std::filesystem::exists(in, ec) && std::filesystem::exists(o.picture, ec) &&
          std::filesystem::equivalent(in, o.picture, ec))
        throw Error(ErrorKind::kOutput, o.picture + ": --picture names an input of this command: refusing to "
                                                    "overwrite it");
    write_picture(o.picture, hand, problem, X_OB, dofs, s, o.table);
  }
  const bool closed_free = !s.closed_collision.object && !s.closed_collision.table;

  if (o.json) {
    json contacts = json::array();
    for (const auto& c : s.contacts)
      contacts.push_back({{"link", c.link},
                          {"position_m", {c.p_O.x(), c.p_O.y(), c.p_O.z()}},
                          {"nearest_m", {c.nearest_O.x(), c.nearest_O.y(), c.nearest_O.z()}},
                          {"distance_mm", c.distance_mm},
                          {"angle_deg", c.angle_deg},
                          {"delta_mm", c.delta_mm}});
    json dv = json::object(), cdv = json::object();
    for (int d = 0; d < hand.dof_count(); ++d) {
      dv[hand.dofs[static_cast<std::size_t>(d)].name] = std::clamp(
          dofs[d], hand.dofs[static_cast<std::size_t>(d)].lower, hand.dofs[static_cast<std::size_t>(d)].upper);
      cdv[hand.dofs[static_cast<std::size_t>(d)].name] = s.closed.dofs[d];
    }
    json self = json::array();
    for (const auto& [a, b] : s.collision.self_pairs) self.push_back({a, b});
    const json out = {{"schema", "graspga.score/1"},
                      {"units", "metres and radians; Q and per-contact terms in millimetres (the paper's convention)"},
                      {"object", o.object},
                      {"hand", hand.name},
                      {"q_to", s.q_to_surface ? "surface (exact closest points of the mesh)" : "points"},
                      {"pose_object", pose_of(X_OB)},
                      {"dof_values", dv},
                      {"q_mm", s.q_mm},
                      {"contacts", contacts},
                      {"collision_free", free},
                      {"collision",
                       {{"object", s.collision.object},
                        {"table", s.collision.table},
                        {"links", s.collision.links},
                        {"self", self},
                        {"grid_penetration_mm", s.grid_penetration_mm}}},
                      {"closed_grasp",
                       {{"pose_object", pose_of(s.closed.X_OB)},
                        {"dof_values", cdv},
                        {"contact_links", s.closed.contact_links},
                        {"contacts", s.closed.contacts.size()},
                        {"collision_free", closed_free},
                        {"force_closure", s.quality.force_closure},
                        {"epsilon", s.quality.epsilon},
                        {"volume", s.quality.volume},
                        {"friction", o.problem.friction}}}};
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << std::fixed << std::setprecision(3) << "Q = " << s.q_mm << " mm (mean of " << s.contacts.size()
            << " contacts' distance + 50 (1 - cos angle); to the "
            << (s.q_to_surface ? "mesh surface, exact" : "object's points") << ")\n";
  std::cout << "  contact                 distance mm  angle deg  delta mm\n";
  for (const auto& c : s.contacts)
    std::cout << "  " << std::left << std::setw(22) << c.link << std::right << std::setw(12) << std::setprecision(2)
              << c.distance_mm << std::setw(11) << std::setprecision(1) << c.angle_deg << std::setw(10)
              << std::setprecision(2) << c.delta_mm << "\n";
  std::cout << (free ? "collision-free" : "COLLIDES") << " (FCL";
  if (s.collision.object) std::cout << "; object";
  if (s.collision.table) std::cout << "; table";
  if (!s.collision.links.empty()) {
    std::cout << ":";
    for (const auto& l : s.collision.links) std::cout << " " << l;
  }
  std::cout << ")";
  if (!s.collision.self_pairs.empty()) {
    std::cout << "; self-contact between";
    for (const auto& [a, b] : s.collision.self_pairs) std::cout << " " << a << "/" << b;
  }
  std::cout << "\nclosed grasp: " << s.closed.contacts.size() << " contacts on";
  for (const auto& l : s.closed.contact_links) std::cout << " " << l;
  std::cout << "; " << (closed_free ? "collision-free" : "COLLIDES") << "; "
            << (s.quality.force_closure ? "force closure" : "no force closure") << ", epsilon " << std::setprecision(4)
            << s.quality.epsilon << ", volume " << std::scientific << std::setprecision(3) << s.quality.volume
            << " (friction " << std::fixed << std::setprecision(2) << o.problem.friction << ")\n";
  return 0;
}

}  // namespace graspga::app
