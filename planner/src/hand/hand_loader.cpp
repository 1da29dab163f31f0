// Loading hands: URDF (liburdfdom) + sidecar (yaml-cpp). Both stay inside this file.
#include <console_bridge/console.h>
#include <unistd.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "graspga/core/error.hpp"
#include "graspga/planner/hand/hand_model.hpp"

namespace graspga {
namespace fs = std::filesystem;
namespace {

constexpr double kSampleSpacing = 0.008;  // metres between collision samples on link surfaces

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw Error(ErrorKind::kBadInput, file + ": " + what);
}

Eigen::Isometry3d to_iso(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  X.linear() =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  return X;
}

Eigen::Vector3d vec3(const YAML::Node& n, const std::string& file, const std::string& what) {
  if (!n || !n.IsSequence() || n.size() != 3) fail(file, what + ": expected a list of 3 numbers");
  Eigen::Vector3d v(n[0].as<double>(), n[1].as<double>(), n[2].as<double>());
  if (!v.allFinite()) fail(file, what + ": not finite");
  return v;
}

/// A hand's link is smaller than a metre: a larger shape is a unit error (millimetres for
/// metres), and its collision samples would grow with its area without bound.
constexpr double kMaxShapeM = 1.0;

/// A hand's frames and points lie within 2 m of the frame they are given in: anything
/// farther is a unit error, and the samples' bins (24 mm cubes, int keys) would overflow.
constexpr double kMaxOffsetM = 2.0;

void check_offset(const Eigen::Vector3d& t, const std::string& file, const std::string& what) {
  if (t.allFinite() && t.norm() <= kMaxOffsetM) return;
  char norm[32];
  std::snprintf(norm, sizeof norm, "%.3g", t.norm());
  fail(file, what + " lies " + norm + " m from its frame (expected at most 2 m: metres, not millimetres?)");
}

void check_shape_size(const CollisionShape& s, const std::string& link, const std::string& file) {
  Eigen::Vector3d extent = s.size;
  if (s.type == ShapeType::kSphere) extent = Eigen::Vector3d::Constant(2 * s.size[0]);
  if (s.type == ShapeType::kCylinder) extent = Eigen::Vector3d(2 * s.size[0], 2 * s.size[0], s.size[1]);
  if (!(extent.minCoeff() >= 0) || !(extent.maxCoeff() <= kMaxShapeM))
    fail(file, "link '" + link + "': a collision shape of " + std::to_string(extent.x()) + " x " +
                   std::to_string(extent.y()) + " x " + std::to_string(extent.z()) +
                   " m (expected sizes from 0 to 1 m: metres, not millimetres?)");
}

void add_samples(Link& link) {
  std::vector<Eigen::Vector3f> pts;
  for (const auto& s : link.shapes) {
    std::vector<Eigen::Vector3d> local;
    local.push_back(Eigen::Vector3d::Zero());
    if (s.type == ShapeType::kBox) {
      const Eigen::Vector3d h = 0.5 * s.size;
      for (int axis = 0; axis < 3; ++axis)
        for (int sign = -1; sign <= 1; sign += 2) {
          const int a = (axis + 1) % 3, b = (axis + 2) % 3;
          const int na = std::max(2, static_cast<int>(std::ceil(s.size[a] / kSampleSpacing)) + 1);
          const int nb = std::max(2, static_cast<int>(std::ceil(s.size[b] / kSampleSpacing)) + 1);
          for (int i = 0; i < na; ++i)
            for (int j = 0; j < nb; ++j) {
              Eigen::Vector3d p;
              p[axis] = sign * h[axis];
              p[a] = -h[a] + s.size[a] * i / (na - 1);
              p[b] = -h[b] + s.size[b] * j / (nb - 1);
              local.push_back(p);
            }
        }
    } else if (s.type == ShapeType::kCylinder) {
      const double r = s.size[0], L = s.size[1];
      const int nl = std::max(2, static_cast<int>(std::ceil(L / kSampleSpacing)) + 1);
      const int nc = std::max(6, static_cast<int>(std::ceil(2 * M_PI * r / kSampleSpacing)));
      for (int i = 0; i < nl; ++i)
        for (int k = 0; k < nc; ++k) {
          const double t = 2 * M_PI * k / nc;
          local.emplace_back(r * std::cos(t), r * std::sin(t), -L / 2 + L * i / (nl - 1));
        }
      for (int sign = -1; sign <= 1; sign += 2) local.emplace_back(0, 0, sign * L / 2);
    } else if (s.type == ShapeType::kMesh) {
      // Its vertices and a seeded area-weighted sampling at about the same spacing.
      for (const auto& v : s.mesh->vertices) local.push_back(v.cast<double>());
      const auto n = static_cast<std::size_t>(std::ceil(s.mesh->surface_area() / (kSampleSpacing * kSampleSpacing)));
      for (const auto& v : sample_surface(*s.mesh, std::max<std::size_t>(n, 1), 1)) local.push_back(v.cast<double>());
    } else {
      const double r = s.size[0];
      const int n = std::max(12, static_cast<int>(4 * M_PI * r * r / (kSampleSpacing * kSampleSpacing)));
      for (int i = 0; i < n; ++i) {  // Fibonacci sphere
        const double z = 1 - 2.0 * (i + 0.5) / n, rho = std::sqrt(1 - z * z), t = M_PI * (3 - std::sqrt(5.0)) * i;
        local.emplace_back(r * rho * std::cos(t), r * rho * std::sin(t), r * z);
      }
    }
    for (const auto& p : local) pts.push_back((s.X_LS * p).cast<float>());
  }
  if (pts.empty()) return;
  // Patches: samples binned in 24 mm cubes of the link frame.
  const float bin = 0.024f;
  std::map<std::tuple<int, int, int>, std::vector<Eigen::Vector3f>> bins;
  for (const auto& p : pts)
    bins[{static_cast<int>(std::floor(p.x() / bin)), static_cast<int>(std::floor(p.y() / bin)),
          static_cast<int>(std::floor(p.z() / bin))}]
        .push_back(p);
  link.samples_L.clear();
  for (const auto& [key, group] : bins) {
    SamplePatch patch;
    patch.begin = static_cast<int>(link.samples_L.size());
    Eigen::Vector3f lo = group[0], hi = group[0];
    for (const auto& p : group) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    patch.center_L = 0.5f * (lo + hi);
    for (const auto& p : group) {
      patch.radius = std::max(patch.radius, (p - patch.center_L).norm());
      link.samples_L.push_back(p);
    }
    patch.end = static_cast<int>(link.samples_L.size());
    link.patches.push_back(patch);
  }
  Eigen::Vector3f lo = pts[0], hi = pts[0];
  for (const auto& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  link.bound_center_L = 0.5f * (lo + hi);
  float r = 0;
  for (const auto& p : pts) r = std::max(r, (p - link.bound_center_L).norm());
  link.bound_radius = r;
}

/// A link's collision mesh: `filename` relative to the URDF's folder (or absolute, or
/// file://); package:// needs a ROS package path, which a hand file here has not.
std::shared_ptr<const TriangleMesh> load_link_mesh(const std::string& urdf_file, const std::string& link,
                                                   std::string filename, const Eigen::Vector3d& scale) {
  if (filename.rfind("package://", 0) == 0)
    fail(urdf_file, "link '" + link + "': mesh '" + filename +
                        "': package:// paths are not resolved; give the path relative to the URDF's folder");
  if (filename.rfind("file://", 0) == 0) filename = filename.substr(7);
  fs::path path(filename);
  if (path.is_relative()) path = fs::path(urdf_file).parent_path() / path;
  if (!scale.allFinite() || (scale.array() <= 0).any())
    fail(urdf_file, "link '" + link + "': mesh scale must be positive");
  TriangleMesh m;
  try {
    m = load_mesh(path.string());
  } catch (const Error& e) {
    fail(urdf_file, "link '" + link + "': collision mesh: " + e.what());
  }
  if (m.empty()) fail(urdf_file, "link '" + link + "': collision mesh " + path.string() + " has no triangles");
  for (auto& v : m.vertices) {
    v = v.cwiseProduct(scale.cast<float>());
    if (!v.allFinite()) fail(urdf_file, "link '" + link + "': collision mesh " + path.string() + ": non-finite vertex");
    check_offset(v.cast<double>(), urdf_file, "link '" + link + "': a vertex of collision mesh " + path.string());
  }
  if (m.signed_volume() < 0)  // outward faces: the sense that gives a positive volume
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return std::make_shared<const TriangleMesh>(std::move(m));
}

void read_urdf(HandModel& hand, const std::string& urdf_file, const std::string& base, const std::string& sidecar) {
  if (!fs::is_regular_file(urdf_file)) fail(sidecar, "the URDF '" + urdf_file + "' it names is not a file");
  std::ifstream in(urdf_file);
  if (!in) fail(sidecar, "the URDF '" + urdf_file + "' it names cannot be opened");
  const std::string xml((std::istreambuf_iterator<char>(in)), {});
  // liburdfdom reports what it could not parse through console_bridge and goes on: a
  // collision element with a malformed size is dropped, the link kept without a shape. Its
  // errors are collected here, and any one of them refuses the file.
  struct Collect : console_bridge::OutputHandler {
    std::vector<std::string> errors;
    void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
      if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
    }
  } collect;
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
  console_bridge::useOutputHandler(&collect);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  if (!collect.errors.empty())
    fail(urdf_file,
         "malformed URDF: liburdfdom says: " + collect.errors.front() +
             (collect.errors.size() > 1 ? " (and " + std::to_string(collect.errors.size() - 1) + " more)" : ""));
  if (!model) fail(urdf_file, "malformed URDF (liburdfdom refused it: check the XML, link and joint names)");
  if (!model->getLink(base)) fail(sidecar, "base_link '" + base + "' is not a link of " + urdf_file);
  // Breadth-first from the base: parents before children.
  std::vector<urdf::LinkConstSharedPtr> order{model->getLink(base)};
  std::map<std::string, int> index{{base, 0}};
  for (std::size_t k = 0; k < order.size(); ++k)
    for (const auto& j : order[k]->child_joints) {
      auto child = model->getLink(j->child_link_name);
      if (!child) fail(urdf_file, "joint '" + j->name + "' names a missing child link '" + j->child_link_name + "'");
      if (index.count(child->name))  // a link reached twice: the joints do not form a tree
        fail(urdf_file, "joint '" + j->name + "' leads back to link '" + child->name +
                            "': the joints form a cycle, not a tree from the base link");
      index[child->name] = static_cast<int>(order.size());
      order.push_back(child);
    }
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto& ul = order[k];
    Link link;
    link.name = ul->name;
    for (const auto& c : ul->collision_array) {
      if (!c || !c->geometry) continue;
      CollisionShape s;
      s.X_LS = to_iso(c->origin);
      check_offset(s.X_LS.translation(), urdf_file, "link '" + ul->name + "': a collision shape's origin");
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          auto b = std::static_pointer_cast<urdf::Box>(c->geometry);
          s.type = ShapeType::kBox;
          s.size = Eigen::Vector3d(b->dim.x, b->dim.y, b->dim.z);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          auto cy = std::static_pointer_cast<urdf::Cylinder>(c->geometry);
          s.type = ShapeType::kCylinder;
          s.size = Eigen::Vector3d(cy->radius, cy->length, 0);
          break;
        }
        case urdf::Geometry::SPHERE: {
          auto sp = std::static_pointer_cast<urdf::Sphere>(c->geometry);
          s.type = ShapeType::kSphere;
          s.size = Eigen::Vector3d(sp->radius, 0, 0);
          break;
        }
        case urdf::Geometry::MESH: {
          auto me = std::static_pointer_cast<urdf::Mesh>(c->geometry);
          s.type = ShapeType::kMesh;
          s.mesh =
              load_link_mesh(urdf_file, ul->name, me->filename, Eigen::Vector3d(me->scale.x, me->scale.y, me->scale.z));
          Eigen::Vector3f lo = s.mesh->vertices[0], hi = lo;
          for (const auto& v : s.mesh->vertices) {
            lo = lo.cwiseMin(v);
            hi = hi.cwiseMax(v);
          }
          s.size = (hi - lo).cast<double>();
          break;
        }
        default:
          fail(urdf_file, "link '" + ul->name + "': unknown collision geometry");
      }
      if (!s.size.allFinite())
        fail(urdf_file, "link '" + ul->name + "': a collision shape's size is not a finite number");
      check_shape_size(s, ul->name, urdf_file);
      link.shapes.push_back(s);
    }
    hand.links.push_back(std::move(link));
  }
  for (std::size_t k = 1; k < order.size(); ++k) {
    const auto& uj = order[k]->parent_joint;
    Joint j;
    j.name = uj->name;
    j.parent_link = index.at(uj->parent_link_name);
    j.child_link = static_cast<int>(k);
    j.X_PJ = to_iso(uj->parent_to_joint_origin_transform);
    check_offset(j.X_PJ.translation(), urdf_file, "joint '" + j.name + "': its origin");
    Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
    switch (uj->type) {
      case urdf::Joint::REVOLUTE:
        j.type = JointType::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        j.type = JointType::kRevolute;
        break;
      case urdf::Joint::PRISMATIC:
        j.type = JointType::kPrismatic;
        break;
      case urdf::Joint::FIXED:
        j.type = JointType::kFixed;
        break;
      default:
        fail(urdf_file, "joint '" + uj->name + "': floating and planar joints are not supported in a hand");
    }
    if (j.type != JointType::kFixed) {
      if (!(axis.norm() > 0)) fail(urdf_file, "joint '" + uj->name + "' has a zero axis");
      j.axis = axis.normalized();
      if (uj->type == urdf::Joint::CONTINUOUS || !uj->limits) {
        j.lower = -M_PI;
        j.upper = M_PI;
      } else {
        j.lower = uj->limits->lower;
        j.upper = uj->limits->upper;
      }
      if (j.lower > j.upper) fail(urdf_file, "joint '" + uj->name + "': lower limit above the upper limit");
    }
    hand.links[k].parent_joint = static_cast<int>(hand.joints.size());
    hand.joints.push_back(j);
  }
  for (auto& l : hand.links) add_samples(l);
}

}  // namespace

/// Every number of a loaded hand finite and every range ordered (NaN passes `lower > upper`),
/// so that `hands --check` and `plan` see the same hand: a NaN box used to pass the loader
/// and fail planning with a misleading "no pregrasp".
static void check_numbers(const HandModel& hand, const std::string& sidecar) {
  auto finite = [&](bool ok, const std::string& file, const std::string& what) {
    if (!ok) fail(file, what + " is not a finite number");
  };
  for (const auto& l : hand.links)
    for (const auto& s : l.shapes) {
      finite(s.size.allFinite(), hand.urdf_path, "link '" + l.name + "': a collision shape's size");
      finite(s.X_LS.matrix().allFinite(), hand.urdf_path, "link '" + l.name + "': a collision shape's origin");
    }
  for (const auto& j : hand.joints)
    if (j.type != JointType::kFixed && !(j.upper - j.lower <= 100))
      fail(hand.urdf_path,
           "joint '" + j.name + "': a range of " + std::to_string(j.upper - j.lower) + " (at most 100 rad or m)");
  for (const auto& j : hand.joints) {
    finite(j.X_PJ.matrix().allFinite(), hand.urdf_path, "joint '" + j.name + "': its origin");
    finite(j.axis.allFinite(), hand.urdf_path, "joint '" + j.name + "': its axis");
    finite(std::isfinite(j.lower) && std::isfinite(j.upper), hand.urdf_path, "joint '" + j.name + "': a limit");
  }
  for (const auto& d : hand.dofs) {
    finite(std::isfinite(d.lower) && std::isfinite(d.upper), sidecar, "dof '" + d.name + "': a limit");
    for (const auto& c : d.couplings)
      finite(std::isfinite(c.ratio) && std::isfinite(c.offset), sidecar,
             "dof '" + d.name + "': the ratio or offset of joint '" + hand.joints[c.joint].name + "'");
  }
  finite(hand.eg_origin.allFinite(), sidecar, "eigengrasps.origin");
  finite(hand.eg_vectors.allFinite(), sidecar, "an eigengrasp vector");
  finite(hand.eg_lower.allFinite() && hand.eg_upper.allFinite(), sidecar, "an eigengrasp amplitude limit");
  for (Eigen::Index r = 0; r < hand.eg_lower.size(); ++r)
    if (hand.eg_lower[r] > hand.eg_upper[r])
      fail(sidecar, "eigengrasps.amplitude_limits[" + std::to_string(r) + "]: lower above upper");
  finite(hand.X_BA.matrix().allFinite(), sidecar, "approach");
  for (const auto& c : hand.contacts)
    finite(c.p_L.allFinite() && c.n_L.allFinite(), sidecar,
           "the contact on link '" + hand.links[static_cast<std::size_t>(c.link)].name + "'");
}

int HandModel::link_index(const std::string& n) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == n) return static_cast<int>(i);
  return -1;
}

int HandModel::joint_index(const std::string& n) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == n) return static_cast<int>(i);
  return -1;
}

HandModel load_hand(const std::string& path) {
  if (!fs::is_regular_file(path)) fail(path, "hand file not found");
  YAML::Node y;
  try {
    y = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    fail(path, std::string("malformed YAML: ") + e.what());
  }
  HandModel hand;
  hand.sidecar_path = path;
  try {
    if (!y.IsMap() || !y["format"] || y["format"].as<std::string>() != "graspga.hand/1")
      fail(path, "not a graspga hand file (expected 'format: graspga.hand/1')");
    for (const char* key : {"name", "urdf", "base_link", "dofs", "eigengrasps", "contacts", "approach"})
      if (!y[key]) fail(path, std::string("missing key '") + key + "'");
    hand.name = y["name"].as<std::string>();
    if (y["notes"]) hand.notes = y["notes"].as<std::string>();
    hand.urdf_path = (fs::path(path).parent_path() / y["urdf"].as<std::string>()).string();
    read_urdf(hand, hand.urdf_path, y["base_link"].as<std::string>(), path);

    for (const auto& d : y["dofs"]) {
      Dof dof;
      dof.name = d["name"].as<std::string>();
      const auto lim = d["limits"];
      if (!lim || lim.size() != 2) fail(path, "dof '" + dof.name + "': expected 'limits: [lower, upper]'");
      dof.lower = lim[0].as<double>();
      dof.upper = lim[1].as<double>();
      if (dof.lower > dof.upper) fail(path, "dof '" + dof.name + "': lower limit above the upper limit");
      if (d["close"]) {
        dof.close = d["close"].as<int>();
        if (dof.close < -1 || dof.close > 1) fail(path, "dof '" + dof.name + "': close must be -1, 0 or 1");
      }
      if (d["compliant"]) dof.compliant = d["compliant"].as<bool>();
      for (const auto& j : d["joints"]) {
        DofCoupling c;
        const std::string jn = j["joint"].as<std::string>();
        c.joint = hand.joint_index(jn);
        if (c.joint < 0)
          fail(path, "dof '" + dof.name + "' drives joint '" + jn + "', which " + hand.urdf_path + " does not have");
        if (hand.joints[c.joint].type == JointType::kFixed)
          fail(path, "dof '" + dof.name + "' drives fixed joint '" + jn + "'");
        c.ratio = j["ratio"] ? j["ratio"].as<double>() : 1.0;
        c.offset = j["offset"] ? j["offset"].as<double>() : 0.0;
        dof.couplings.push_back(c);
      }
      if (dof.couplings.empty()) fail(path, "dof '" + dof.name + "' drives no joint");
      hand.dofs.push_back(dof);
    }
    if (hand.dofs.empty()) fail(path, "a hand needs at least one dof");
    std::set<int> driven;
    for (const auto& d : hand.dofs)
      for (const auto& c : d.couplings)
        if (!driven.insert(c.joint).second)
          fail(path, "joint '" + hand.joints[c.joint].name + "' is driven by two dofs");

    const int n = hand.dof_count();
    const auto eg = y["eigengrasps"];
    const auto origin = eg["origin"].as<std::vector<double>>();
    if (static_cast<int>(origin.size()) != n)
      fail(path, "eigengrasps.origin: expected " + std::to_string(n) + " values (one per dof), got " +
                     std::to_string(origin.size()));
    hand.eg_origin = Eigen::Map<const Eigen::VectorXd>(origin.data(), n);
    const auto vecs = eg["vectors"];
    if (!vecs || vecs.size() == 0) fail(path, "eigengrasps.vectors: at least one eigengrasp is needed");
    hand.eg_vectors.resize(static_cast<Eigen::Index>(vecs.size()), n);
    for (std::size_t r = 0; r < vecs.size(); ++r) {
      const auto v = vecs[r].as<std::vector<double>>();
      if (static_cast<int>(v.size()) != n)
        fail(path, "eigengrasps.vectors[" + std::to_string(r) + "]: expected " + std::to_string(n) + " values, got " +
                       std::to_string(v.size()));
      for (int c = 0; c < n; ++c) hand.eg_vectors(static_cast<Eigen::Index>(r), c) = v[static_cast<std::size_t>(c)];
      if (hand.eg_vectors.row(static_cast<Eigen::Index>(r)).norm() == 0)
        fail(path, "eigengrasp " + std::to_string(r) + " is zero");
      hand.eg_names.push_back("EG" + std::to_string(r));
    }
    const auto lims = eg["amplitude_limits"];
    const Eigen::Index b = hand.eg_vectors.rows();
    hand.eg_lower = Eigen::VectorXd::Constant(b, -4.0);
    hand.eg_upper = Eigen::VectorXd::Constant(b, 4.0);
    if (lims) {
      if (static_cast<Eigen::Index>(lims.size()) != b)
        fail(path, "eigengrasps.amplitude_limits: one [lower, upper] per eigengrasp");
      for (Eigen::Index r = 0; r < b; ++r) {
        hand.eg_lower[r] = lims[static_cast<std::size_t>(r)][0].as<double>();
        hand.eg_upper[r] = lims[static_cast<std::size_t>(r)][1].as<double>();
      }
    }

    const Eigen::Vector3d pa = vec3(y["approach"]["position"], path, "approach.position");
    check_offset(pa, path, "approach.position");
    const Eigen::Vector3d za_raw = vec3(y["approach"]["direction"], path, "approach.direction");
    if (!(za_raw.norm() > 1e-9)) fail(path, "approach.direction must be a non-zero vector");
    const Eigen::Vector3d za = za_raw.normalized();
    Eigen::Vector3d ya = vec3(y["approach"]["up"], path, "approach.up");
    ya = (ya - za * za.dot(ya));
    if (ya.norm() < 1e-9) fail(path, "approach.up must not be parallel to approach.direction");
    ya.normalize();
    hand.X_BA.linear().col(0) = ya.cross(za);
    hand.X_BA.linear().col(1) = ya;
    hand.X_BA.linear().col(2) = za;
    hand.X_BA.translation() = pa;

    for (const auto& c : y["contacts"]) {
      VirtualContact vc;
      const std::string ln = c["link"].as<std::string>();
      vc.link = hand.link_index(ln);
      if (vc.link < 0) fail(path, "contact on link '" + ln + "', which " + hand.urdf_path + " does not have");
      vc.p_L = vec3(c["position"], path, "contact position");
      check_offset(vc.p_L, path, "a contact position");
      vc.n_L = vec3(c["normal"], path, "contact normal");
      if (vc.n_L.norm() < 1e-9) fail(path, "contact on '" + ln + "' has a zero normal");
      vc.n_L.normalize();
      hand.contacts.push_back(vc);
    }
    if (hand.contacts.empty()) fail(path, "a hand needs at least one virtual contact");
  } catch (const YAML::Exception& e) {
    fail(path, std::string("malformed entry: ") + e.what());
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {  // a read error of a file it names, or the like
    fail(path, std::string("cannot be loaded: ") + e.what());
  }
  check_numbers(hand, path);
  return hand;
}

std::vector<std::string> hand_search_path() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("GRASPGA_HAND_PATH")) {
    std::string s(env);
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t end = std::min(s.find(':', start), s.size());
      if (end > start) dirs.push_back(s.substr(start, end - start));
      start = end + 1;
    }
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const fs::path& p : {exe.parent_path() / "../../data/hands", exe.parent_path() / "../share/graspga/hands"})
      if (fs::is_directory(p)) dirs.push_back(fs::weakly_canonical(p).string());
  }
  const std::string bundled = std::string(GRASPGA_DATA_DIR) + "/hands";
  if (fs::is_directory(bundled) &&
      std::find(dirs.begin(), dirs.end(), fs::weakly_canonical(bundled).string()) == dirs.end())
    dirs.push_back(fs::weakly_canonical(bundled).string());
  return dirs;
}

std::vector<std::string> list_hands() {
  std::vector<std::string> out;
  for (const auto& d : hand_search_path()) {
    std::error_code ec;
    std::vector<std::string> here;
    for (const auto& e : fs::directory_iterator(d, ec)) {
      if (e.path().extension() != ".yaml" && e.path().extension() != ".yml") continue;
      // Regular files only (a FIFO would block the listing), and only their head: the
      // format line comes first in every hand file.
      if (!e.is_regular_file(ec)) continue;
      std::ifstream in(e.path());
      std::string text(4096, '\0');
      in.read(&text[0], static_cast<std::streamsize>(text.size()));
      text.resize(static_cast<std::size_t>(in.gcount()));
      if (text.find("graspga.hand/1") != std::string::npos) here.push_back(e.path().string());
    }
    std::sort(here.begin(), here.end());
    out.insert(out.end(), here.begin(), here.end());
  }
  return out;
}

std::string find_hand(const std::string& name) {
  if (fs::is_regular_file(name)) return name;
  for (const auto& p : list_hands())
    if (fs::path(p).stem() == name) return p;
  std::string known;
  for (const auto& p : list_hands()) known += (known.empty() ? "" : ", ") + fs::path(p).stem().string();
  throw Error(ErrorKind::kUsage, "unknown hand '" + name + "' (found: " + (known.empty() ? "none" : known) +
                                     "; give a path to a sidecar .yaml or set GRASPGA_HAND_PATH)");
}

}  // namespace graspga
