#include "graspga/pipeline/result_json.hpp"

#include <iomanip>
#include <sstream>

#include "plan_run.hpp"

namespace graspga {
using nlohmann::json;

namespace detail {

json pose_json(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  json m = json::array();
  for (int i = 0; i < 4; ++i) m.push_back(json::array({X(i, 0), X(i, 1), X(i, 2), X(i, 3)}));
  return {{"position_m", vec3(X.translation())},
          {"quaternion_xyzw", json::array({q.x(), q.y(), q.z(), q.w()})},
          {"matrix", m}};
}

namespace {

/// One reported grasp. Poses in O, and in the output frame: the camera frame C (F with
/// several views; then, with X_WF, also in W as *_world) or, when `world`, in W only.
json grasp_json(const HandModel& hand, const ObjectModel& model, const PlannedGrasp& c, std::size_t rank,
                double friction, const Eigen::Isometry3d* X_WF, bool world) {
  const Eigen::Isometry3d X_out_O = world ? *X_WF * model.X_CO.cast<double>() : model.X_CO.cast<double>();
  const std::string in = world ? "_world" : "_camera";
  std::vector<Eigen::Vector3d> contact_points;
  for (const auto& gc : c.closed.contacts) contact_points.push_back(gc.p_O);
  const ObservedSupport seen = observed_support(model, contact_points);
  const Pregrasp& p = c.pregrasp;
  json dofs = json::object(), joints = json::object(), cdofs = json::object(), cjoints = json::object(),
       sdofs = json::object();
  for (int d = 0; d < hand.dof_count(); ++d) {
    dofs[hand.dofs[static_cast<std::size_t>(d)].name] = p.dofs[d];
    sdofs[hand.dofs[static_cast<std::size_t>(d)].name] = c.start.dofs[d];
    cdofs[hand.dofs[static_cast<std::size_t>(d)].name] = c.closed.dofs[d];
  }
  for (std::size_t k = 0; k < hand.joints.size(); ++k) {
    if (hand.joints[k].type == JointType::kFixed) continue;
    joints[hand.joints[k].name] = p.joints[static_cast<Eigen::Index>(k)];
    cjoints[hand.joints[k].name] = c.closed.state.joints[static_cast<Eigen::Index>(k)];
  }
  json contacts = json::array();
  for (std::size_t i = 0; i < hand.contacts.size(); ++i)
    contacts.push_back({{"link", hand.links[static_cast<std::size_t>(hand.contacts[i].link)].name},
                        {"distance_mm", p.contact_distance_mm[i]},
                        {"delta_mm", p.contact_delta_mm[i]}});
  json amps = json::array();
  for (int e = 0; e < p.amplitudes.size(); ++e) amps.push_back(p.amplitudes[e]);
  json g = {{"rank", rank},
            {"q_mm", p.q_mm},
            {"collision_free", true},  // select_pregrasps reports only what FCL passed
            {"pose" + in, pose_json(X_out_O * p.X_OB)},
            {"pose_object", pose_json(p.X_OB)},
            {"genes", p.genes},
            {"eigengrasp_amplitudes", amps},
            {"dof_values", dofs},
            {"joint_values", joints},
            {"contacts", contacts},
            {"execution",
             {{"start_pose" + in, pose_json(X_out_O * c.start.X_OB)},
              {"start_pose_object", pose_json(c.start.X_OB)},
              {"start_dof_values", sdofs},
              {"approach_direction" + in, vec3(X_out_O.linear() * c.start.approach_O)},
              {"approach_direction_object", vec3(c.start.approach_O)},
              {"standoff_m", c.start.distance_m},
              {"start_clear_of_model", c.start.clear},
              {"approach_max_m", c.approach_max_m},
              {"refined_steps", c.refined_steps},
              {"approach_travelled_m", c.closed.approach_m}}},
            {"closed_grasp",
             {{"pose" + in, pose_json(X_out_O * c.closed.X_OB)},
              {"pose_object", pose_json(c.closed.X_OB)},
              {"dof_values", cdofs},
              {"joint_values", cjoints},
              {"contact_links", c.closed.contact_links},
              {"contacts", c.closed.contacts.size()},
              {"collision_free", c.closed_collision_free},
              {"force_closure", c.quality.force_closure},
              {"epsilon", c.quality.epsilon},
              {"volume", c.quality.volume},
              {"friction", friction},
              {"contacts_on_observed", seen.on_observed},
              {"contacts_on_inferred", seen.on_inferred},
              {"farthest_contact_from_observed_m", contact_points.empty() ? json(nullptr) : json(seen.farthest_m)}}}};
  if (X_WF && !world) {  // several views with their poses: the same poses in their world too
    g["pose_world"] = pose_json(*X_WF * X_out_O * p.X_OB);
    g["execution"]["start_pose_world"] = pose_json(*X_WF * X_out_O * c.start.X_OB);
    g["execution"]["approach_direction_world"] = vec3(X_WF->linear() * X_out_O.linear() * c.start.approach_O);
    g["closed_grasp"]["pose_world"] = pose_json(*X_WF * X_out_O * c.closed.X_OB);
  }
  return g;
}

}  // namespace

json grasps_json(const PlanRun& run) {
  const HandModel& hand = run.problem.hand();
  const PlanResult& r = run.result;
  const LoadedInput& input = run.perceived.input;
  const Eigen::Isometry3d X_CO = run.model.X_CO.cast<double>();
  const InputSpec& spec = run.perception.input;
  const bool world = run.perception.world_frame() && !run.perceived.views.empty();
  const Eigen::Isometry3d& X_WF = run.perceived.X_WF;
  json j;
  j["schema"] = "graspga.grasps/1";
  j["units"] = "metres and radians; Q and per-contact terms in millimetres (the paper's convention)";
  j["frames"] = {
      {"output", world ? "world: every pose and direction in the views' world W (the poses' frame; *_world keys)"
                       : "camera: poses and directions in C (*_camera keys)"},
      {"camera", !run.perceived.views.empty()
                     ? "the first view's camera optical frame C (x right, y down, z forward); *_world: the same in "
                       "the views' world W (X_WF in input.multi_view)"
                 : run.model.has_table ? "camera optical frame C (x right, y down, z forward)"
                                       : "the input's own frame C (the mesh's or the cloud's)"},
      {"object", run.model.has_table
                     ? "object frame O: origin at the base centre on the table, z up along the table normal"
                     : "object frame O: C's axes, origin at the bottom centre of the object's box (no table)"},
      {"hand", "the pose given is that of the hand's URDF base link"}};
  j["input"] = {{"path", spec.path}, {"intrinsics", spec.intrinsics_path}, {"points", input.cloud.size()}};
  if (!run.perceived.views.empty()) j["input"]["multi_view"] = views_json(run.perceived);
  j["hand"] = {
      {"name", hand.name},        {"sidecar", hand.sidecar_path},           {"urdf", hand.urdf_path},
      {"dofs", hand.dof_count()}, {"eigengrasps", hand.eigengrasp_count()}, {"contacts", hand.contacts.size()}};
  j["status"] = to_string(r.status);
  {  // the options in force, as --config reads them back
    PipelineParams echo;
    echo.perception = run.perception;
    echo.perception.input.intrinsics_path = run.perception.intrinsics_given;  // as given: for every view
    if (run.perception.multi_view()) echo.perception.input.rgb_path.clear();    // each view's own
    echo.planner = run.params;
    echo.hand = hand.name;
    try {  // a bundled hand or one on GRASPGA_HAND_PATH by its name, else its sidecar
      if (find_hand(hand.name) != hand.sidecar_path) echo.hand = hand.sidecar_path;
    } catch (const Error&) {
      echo.hand = hand.sidecar_path;
    }
    j["params"] = config_json(echo);
  }
  j["planner"] = {{"name", r.search.planner},
                  {"threads", r.threads},
                  {"status", to_string(r.search.status)},
                  {"evaluations", r.search.evaluations},
                  {"generations", r.search.generations},
                  {"escalated", r.escalated},
                  {"escalation_steps", r.escalation_steps}};
  const ObjectGeometry& object = run.problem.object();
  j["object"] = {{"id", run.perceived.target},
                 {world ? "X_WO" : "X_CO", pose_json(world ? X_WF * X_CO : X_CO)},
                 {"extent_O_m", vec3(object.extent_O_m)},
                 {"radius_m", object.radius_m},
                 {"points", run.model.points_C.size()},
                 {"observed_points", run.model.observed_count()},
                 {"carved_points", run.model.carved_count},
                 {"free_space", run.model.free_space},
                 {"mesh_triangles", run.model.mesh_C.triangles.size()}};
  const Plane& plane = run.perceived.scene.plane;
  if (world) {  // n_W . x + d_W = 0 with n_W = R_WF n_C, d_W = d - n_W . p_WF
    const Eigen::Vector3d n_W = X_WF.linear() * plane.normal_C.cast<double>();
    j["table_plane_W"] = run.perceived.scene.has_table
                             ? json::array({n_W.x(), n_W.y(), n_W.z(), plane.d - n_W.dot(X_WF.translation())})
                             : json(nullptr);
  } else {
    j["table_plane_C"] = run.perceived.scene.has_table
                             ? json::array({plane.normal_C.x(), plane.normal_C.y(), plane.normal_C.z(), plane.d})
                             : json(nullptr);
  }
  const ObjectSegment& target = run.perceived.scene.objects[static_cast<std::size_t>(run.perceived.target)];
  j["segmentation"] = {{"plane", run.perceived.scene.plane_report},
                       {"has_table", run.perceived.scene.has_table},
                       {"up_given", run.perception.seg.plane.up_hint_C.has_value()},
                       {"objects", run.perceived.scene.objects.size()},
                       {"target_status", target.status()},
                       {"target_cut_by", target.cut_by},
                       {"unaccounted_near_target", run.perceived.unaccounted_near_target}};
  j["pregrasps"] = json::array();
  for (std::size_t rank = 0; rank < r.grasps.size(); ++rank)
    j["pregrasps"].push_back(grasp_json(hand, run.model, r.grasps[rank], rank, run.params.problem.friction,
                                        run.perceived.views.empty() ? nullptr : &run.perceived.X_WF, world));
  j["verification"] = {{"candidates_examined", r.selection.candidates},
                       {"rejected_by_fcl", r.selection.rejected_by_fcl},
                       {"rejected_by_max_q", r.selection.rejected_by_q},
                       {"max_q_mm", run.params.selection.max_q_mm}};
  if (!r.diagnosis.empty()) j["diagnosis"] = r.diagnosis;
  std::vector<std::string> warnings = run.perceived.warnings;
  warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
  if (!r.grasps.empty()) {
    const auto& best = j["pregrasps"][0]["closed_grasp"];
    const int inferred = best["contacts_on_inferred"];
    if (inferred > 0)
      warnings.push_back("grasp 0 touches inferred surface: " + std::to_string(inferred) + " of its " +
                         std::to_string(inferred + best["contacts_on_observed"].get<int>()) +
                         " contacts lie more than 1 cm from every observed point (the completion guessed that side)");
  }
  if (!warnings.empty()) j["warnings"] = warnings;
  return j;
}

}  // namespace detail

namespace {

/// A pose as its 4 x 4 matrix, row by row.
template <class Scalar>
json matrix(const Eigen::Transform<Scalar, 3, Eigen::Isometry>& X) {
  json m = json::array();
  for (int i = 0; i < 4; ++i) m.push_back(json::array({X(i, 0), X(i, 1), X(i, 2), X(i, 3)}));
  return m;
}

json vec(const Eigen::Vector3f& v) { return json::array({v.x(), v.y(), v.z()}); }

}  // namespace

json config_json(const PipelineParams& params) {
  json j = json::object();
  for (const ParamField& f : param_fields(params)) {
    json* at = f.group.empty() ? &j : &j[f.group];
    using K = ParamField::Kind;
    switch (f.kind) {
      case K::kValue:
      case K::kLength:
        (*at)[f.name] = json::parse(f.values.at(0));
        break;
      case K::kChoice:
      case K::kText:
        if (!f.values.empty()) (*at)[f.name] = f.values[0];
        break;
      case K::kTexts:
        if (!f.values.empty()) (*at)[f.name] = f.values;
        break;
      case K::kFlag:
        if (f.values.at(0) == "true") (*at)[f.name] = true;
        break;
      case K::kNumbers:
        if (!f.values.empty()) {
          json a = json::array();
          for (const auto& v : f.values) a.push_back(json::parse(v));
          (*at)[f.name] = a;
        }
        break;
      case K::kOptional:
        if (!f.values.empty()) (*at)[f.name] = json::parse(f.values[0]);
        break;
    }
  }
  return j;
}

nlohmann::json views_json(const Perceived& perceived) {
  json views = json::array();
  for (const auto& v : perceived.views)
    views.push_back({{"path", v.name},
                     {"points", v.points},
                     {"X_WC", matrix(v.X_WC)},
                     {"X_FC", matrix(v.X_FC)},
                     {"overlap", v.overlap},
                     {"refined", v.refined},
                     {"constrained_directions", v.constrained_directions},
                     {"free_space_conflicts_before", v.conflicts_before},
                     {"free_space_conflicts_after", v.conflicts_after},
                     {"correction_mm", v.correction_mm},
                     {"correction_deg", v.correction_deg},
                     {"residual_before_mm", v.residual_before_mm},
                     {"residual_mm", v.residual_mm},
                     {"note", v.note}});
  return {{"frame", "F: the first view's camera frame; X_WF is its pose in the poses' world"},
          {"X_WF", matrix(perceived.X_WF)},
          {"fusion_ms", perceived.fusion_ms},
          {"views", views}};
}

json segments_json(const PerceptionParams& po, const Perceived& perceived, const std::vector<ObjectModel>& models) {
  const LoadedInput& input = perceived.input;
  const Scene& scene = perceived.scene;
  const int target = perceived.target;
  json j;
  j["schema"] = "graspga.segments/1";
  j["input"] = {{"path", po.input.path},
                {"kind", input.kind == InputKind::kDepthImage ? "depth_image"
                         : input.kind == InputKind::kPcd      ? "pcd"
                         : input.kind == InputKind::kMesh     ? "mesh"
                                                              : "ply"},
                {"points", input.cloud.size()},
                {"finite_points", input.cloud.count_finite()},
                {"organized", input.cloud.organized()},
                {"width", input.cloud.width},
                {"height", input.cloud.height}};
  if (!perceived.views.empty()) j["input"]["multi_view"] = views_json(perceived);
  if (input.intrinsics)
    j["input"]["intrinsics"] = {{"fx", input.intrinsics->fx},
                                {"fy", input.intrinsics->fy},
                                {"cx", input.intrinsics->cx},
                                {"cy", input.intrinsics->cy}};
  j["frame"] = "camera optical frame (x right, y down, z forward), metres";
  json candidates = json::array();
  for (const auto& c : scene.candidates)
    candidates.push_back(
        {{"coefficients", {c.plane.normal_C.x(), c.plane.normal_C.y(), c.plane.normal_C.z(), c.plane.d}},
         {"inliers", c.plane.inlier_count},
         {"score", c.score},
         {"objects_complete", c.complete},
         {"objects_cut", c.cut},
         {"furniture", c.furniture}});
  j["plane"] = {
      {"coefficients", {scene.plane.normal_C.x(), scene.plane.normal_C.y(), scene.plane.normal_C.z(), scene.plane.d}},
      {"equation", "a x + b y + c z + d = 0, (a, b, c) unit, up: the side the objects stand on"},
      {"inliers", scene.plane.inlier_count},
      {"has_table", scene.has_table},
      {"up_given", po.seg.plane.up_hint_C.has_value()},
      {"report", scene.plane_report},
      {"candidates", candidates}};
  j["filtered_points"] = scene.filtered_point_count;
  j["target"] = target >= 0 ? json(target) : json(nullptr);
  if (target >= 0) j["unaccounted_near_target"] = perceived.unaccounted_near_target;
  if (!perceived.target_error.empty()) j["target_error"] = perceived.target_error;
  j["objects"] = json::array();
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const auto& o = scene.objects[k];
    const std::string stem = "object_" + std::to_string(k);
    json e = {{"id", o.id},
              {"label", o.id + 2},
              {"target", o.id == target},
              {"status", o.status()},
              {"cut_by", o.cut_by},
              {"points", o.points_C.size()},
              {"input_points", o.input_point_count},
              {"centroid_m", vec(o.centroid_C)},
              {"bbox_min_m", vec(o.bbox_min_C)},
              {"bbox_max_m", vec(o.bbox_max_C)},
              {"height_above_table_m", o.height_m}};
    if (k < models.size()) {
      const auto& m = models[k];
      const std::size_t inferred = m.points_C.size() - m.observed_count();
      e["model"] = {{"X_CO", matrix(m.X_CO)},
                    {"extent_O_m", vec(m.extent_O)},
                    {"radius_m", m.radius_m},
                    {"observed_points", m.observed_count()},
                    {"inferred_points", inferred},
                    {"inferred_share", m.points_C.empty() ? 0.0 : double(inferred) / double(m.points_C.size())},
                    {"carved_points", m.carved_count},
                    {"free_space", m.free_space},
                    {"completion", to_string(po.recon.completion)},
                    {"completion_done", m.completion},
                    {"mirror_axis_shift_m", m.mirror_shift_m},
                    {"mesh", to_string(po.recon.mesh)},
                    {"mesh_vertices", m.mesh_C.vertices.size()},
                    {"mesh_triangles", m.mesh_C.triangles.size()},
                    {"mesh_open_edges", m.mesh_C.open_edge_count()}};
      e["files"] = {{"cloud", stem + ".pcd"},
                    {"completed_cloud", stem + "_completed.pcd"},
                    {"mesh_ply", stem + ".ply"},
                    {"mesh_obj", stem + ".obj"}};
    }
    j["objects"].push_back(e);
  }
  if (!perceived.warnings.empty()) j["warnings"] = perceived.warnings;
  return j;
}

}  // namespace graspga
