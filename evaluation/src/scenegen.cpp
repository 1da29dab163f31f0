#include "graspga/evaluation/scenegen.hpp"

#include "graspga/core/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "graspga/core/error.hpp"
#include "graspga/core/random.hpp"
#include "graspga/perception/io.hpp"

namespace graspga::scenegen {

const std::vector<std::string>& sample_object_names() {
  static const std::vector<std::string> names{"glass", "saucer", "toothpaste", "bottle"};
  return names;
}

const std::vector<std::string>& benchmark_object_names() {
  static const std::vector<std::string> names{"glass", "saucer", "toothpaste", "bottle", "mustard", "gelatin"};
  return names;
}

TriangleMesh benchmark_object_mesh(const std::string& name, const std::string& ycb) {
  if (name == "mustard" || name == "gelatin") {
    const std::string file =
        ycb + "/" + (name == "mustard" ? "mustard_bottle" : "gelatin_box") + "/textured_simple_reoriented.obj";
    if (!std::filesystem::is_regular_file(file))
      throw Error(ErrorKind::kBadInput,
                  file + ": YCB mesh not found (give --ycb, or leave " + name + " out of --objects)");
    return load_obj(file);
  }
  return make_sample_object(name);
}

TriangleMesh make_sample_object(const std::string& name) {
  using V = Eigen::Vector2f;
  if (name == "glass")  // tumbler: 64 mm base, 72 mm rim, 120 mm tall, 3 mm wall, 12 mm foot
    return make_revolution(
        {V(0, 0), V(0.032f, 0), V(0.036f, 0.12f), V(0.033f, 0.12f), V(0.0295f, 0.012f), V(0, 0.012f)}, 48);
  if (name == "saucer")  // 150 mm across, 20 mm tall, a dished top
    return make_revolution(
        {V(0, 0), V(0.045f, 0), V(0.05f, 0.006f), V(0.075f, 0.018f), V(0.073f, 0.02f), V(0.048f, 0.01f), V(0, 0.008f)},
        64);
  if (name == "toothpaste") return make_box(0.19f, 0.045f, 0.04f);
  if (name == "cylinder")  // the simulator's test object: 70 mm across, 120 mm tall, capped, 128 segments
    return make_revolution({V(0, 0), V(0.035f, 0), V(0.035f, 0.12f), V(0, 0.12f)}, 128);
  if (name == "bottle")  // 70 mm body, shoulder, 26 mm neck, 240 mm tall
    return make_revolution(
        {V(0, 0), V(0.035f, 0), V(0.035f, 0.15f), V(0.03f, 0.18f), V(0.014f, 0.2f), V(0.013f, 0.24f), V(0, 0.24f)}, 48);
  throw Error(ErrorKind::kUsage,
              "unknown sample object '" + name + "' (expected glass, saucer, toothpaste, bottle or cylinder)");
}

namespace {

Rgb8 default_color(const std::string& name) {
  if (name == "glass") return {150, 190, 220};
  if (name == "saucer") return {235, 235, 225};
  if (name == "toothpaste") return {200, 40, 40};
  if (name == "bottle") return {60, 150, 60};
  return {180, 180, 180};
}

/// A flat rectangle split into cells (so near-plane culling only drops what is behind).
void add_grid(TriangleMesh& m, const Eigen::Vector3f& origin, const Eigen::Vector3f& du, const Eigen::Vector3f& dv,
              int nu, int nv) {
  const int base = static_cast<int>(m.vertices.size());
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i)
      m.vertices.push_back(origin + du * (static_cast<float>(i) / nu) + dv * (static_cast<float>(j) / nv));
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int a = base + j * (nu + 1) + i, b = a + 1, c = a + nu + 2, d = a + nu + 1;
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
}

Eigen::Isometry3f look_at(const Eigen::Vector3f& eye, const Eigen::Vector3f& target) {
  const Eigen::Vector3f z = (target - eye).normalized();
  Eigen::Vector3f x = z.cross(Eigen::Vector3f::UnitZ());
  if (x.norm() < 1e-6f) x = Eigen::Vector3f::UnitX();
  x.normalize();
  const Eigen::Vector3f y = z.cross(x);
  Eigen::Isometry3f X = Eigen::Isometry3f::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = eye;
  return X;
}

struct Surface {
  TriangleMesh mesh_W;
  std::uint16_t label;
  Rgb8 color;
};

}  // namespace

std::uint64_t scene_seed(std::uint64_t seed, int view) { return seed * 1000 + static_cast<std::uint64_t>(view); }

ViewParams sample_view(std::uint64_t seed, int view, double distance_m, double elevation_deg) {
  const std::uint64_t s = scene_seed(seed, view);
  ViewParams vp;
  vp.distance_m = distance_m;
  vp.elevation_deg = view == 0 ? elevation_deg : elevation_deg + static_cast<double>((s * 7919) % 21) - 10.0;
  vp.azimuth_deg = view == 0 ? 0.0 : static_cast<double>((s * 104729) % 61) - 30.0;
  vp.object_yaw_deg = static_cast<double>((s * 31) % 90);
  return vp;
}

SceneSpec make_tabletop_scene(const std::vector<std::string>& names, const ViewParams& view, std::uint64_t seed) {
  std::vector<std::pair<std::string, TriangleMesh>> objects;
  for (const auto& n : names) objects.emplace_back(n, make_sample_object(n));
  return make_tabletop_scene(objects, view, seed);
}

SceneSpec make_tabletop_scene(const std::vector<std::pair<std::string, TriangleMesh>>& objects, const ViewParams& view,
                              std::uint64_t seed) {
  SceneSpec s;
  s.seed = seed;
  s.K.fx = s.K.fy = 525.0;
  s.K.cx = 319.5;
  s.K.cy = 239.5;
  s.K.width = 640;
  s.K.height = 480;
  // Row along world y, 4 cm gaps between footprints.
  std::vector<float> widths;
  float total = 0, top = 0;
  for (const auto& [n, mesh] : objects) {
    SceneObject o;
    o.name = n;
    o.mesh_O = mesh;
    o.color = default_color(n);
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
    for (const auto& v : o.mesh_O.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    // Base on the table, footprint centred (the sample objects already are).
    const Eigen::Vector3f shift(-0.5f * (lo.x() + hi.x()), -0.5f * (lo.y() + hi.y()), -lo.z());
    if (shift.norm() > 1e-6f) o.mesh_O.transform(Eigen::Isometry3f(Eigen::Translation3f(shift)));
    hi -= lo;
    lo.setZero();
    widths.push_back(std::max(hi.x() - lo.x(), hi.y() - lo.y()));
    total += widths.back();
    top = std::max(top, hi.z());
    s.objects.push_back(std::move(o));
  }
  total += 0.04f * static_cast<float>(objects.empty() ? 0 : objects.size() - 1);
  float y = -0.5f * total;
  for (std::size_t k = 0; k < s.objects.size(); ++k) {
    auto& o = s.objects[k];
    o.X_WO = Eigen::Translation3f(0.f, y + 0.5f * widths[k], 0.f) *
             Eigen::AngleAxisf(static_cast<float>((view.object_yaw_deg + 37.0 * k) * M_PI / 180.0),
                               Eigen::Vector3f::UnitZ());
    y += widths[k] + 0.04f;
  }
  const Eigen::Vector3f target(0.f, 0.f, 0.5f * top);
  const double el = view.elevation_deg * M_PI / 180.0, az = view.azimuth_deg * M_PI / 180.0;
  const Eigen::Vector3f eye =
      target + static_cast<float>(view.distance_m) * Eigen::Vector3f(static_cast<float>(-std::cos(el) * std::cos(az)),
                                                                     static_cast<float>(-std::cos(el) * std::sin(az)),
                                                                     static_cast<float>(std::sin(el)));
  s.X_WC = look_at(eye, target);
  return s;
}

Rendering render(const SceneSpec& spec) {
  const int W = spec.K.width, H = spec.K.height;
  std::vector<Surface> surfaces;
  {
    Surface table;
    table.label = 1;
    table.color = {160, 120, 80};
    const float tx = spec.table_size_m.x(), ty = spec.table_size_m.y();
    add_grid(table.mesh_W, {-0.5f * tx, -0.5f * ty, 0.f}, {tx, 0, 0}, {0, ty, 0}, 24, 18);
    surfaces.push_back(std::move(table));
  }
  if (spec.floor_and_wall) {
    Surface bg;
    bg.label = 0;
    bg.color = {90, 90, 100};
    add_grid(bg.mesh_W, {-3.f, -3.f, -0.75f}, {6.f, 0, 0}, {0, 6.f, 0}, 30, 30);  // floor
    add_grid(bg.mesh_W, {1.2f, -3.f, -0.75f}, {0, 6.f, 0}, {0, 0, 3.f}, 30, 15);  // wall behind
    surfaces.push_back(std::move(bg));
  }
  for (std::size_t k = 0; k < spec.objects.size(); ++k) {
    Surface s;
    s.label = static_cast<std::uint16_t>(2 + k);
    s.color = spec.objects[k].color;
    s.mesh_W = spec.objects[k].mesh_O;
    s.mesh_W.transform(spec.objects[k].X_WO);
    surfaces.push_back(std::move(s));
  }

  const Eigen::Isometry3f X_CW = spec.X_WC.inverse();
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> zbuf(static_cast<std::size_t>(W) * H, inf);
  std::vector<std::uint16_t> label(zbuf.size(), 0);
  std::vector<Rgb8> colour(zbuf.size(), Rgb8{0, 0, 0});
  const float fx = static_cast<float>(spec.K.fx), fy = static_cast<float>(spec.K.fy);
  const float cx = static_cast<float>(spec.K.cx), cy = static_cast<float>(spec.K.cy);
  for (const auto& s : surfaces) {
    for (const auto& t : s.mesh_W.triangles) {
      Eigen::Vector3f P[3];
      float u[3], v[3];
      bool ok = true;
      for (int k = 0; k < 3; ++k) {
        P[k] = X_CW * s.mesh_W.vertices[t[k]];
        if (P[k].z() < 0.05f) ok = false;
        u[k] = fx * P[k].x() / P[k].z() + cx;
        v[k] = fy * P[k].y() / P[k].z() + cy;
      }
      if (!ok) continue;
      const float area = (u[1] - u[0]) * (v[2] - v[0]) - (u[2] - u[0]) * (v[1] - v[0]);
      if (std::abs(area) < 1e-9f) continue;
      const Eigen::Vector3f n = (P[1] - P[0]).cross(P[2] - P[0]).normalized();
      const Eigen::Vector3f centre = (P[0] + P[1] + P[2]) / 3.f;
      const float shade = 0.35f + 0.65f * std::abs(n.dot(centre.normalized()));
      const Rgb8 c{static_cast<std::uint8_t>(s.color[0] * shade), static_cast<std::uint8_t>(s.color[1] * shade),
                   static_cast<std::uint8_t>(s.color[2] * shade)};
      const int u0 = std::max(0, static_cast<int>(std::floor(std::min({u[0], u[1], u[2]}))));
      const int u1 = std::min(W - 1, static_cast<int>(std::ceil(std::max({u[0], u[1], u[2]}))));
      const int v0 = std::max(0, static_cast<int>(std::floor(std::min({v[0], v[1], v[2]}))));
      const int v1 = std::min(H - 1, static_cast<int>(std::ceil(std::max({v[0], v[1], v[2]}))));
      for (int pv = v0; pv <= v1; ++pv)
        for (int pu = u0; pu <= u1; ++pu) {
          const float x = static_cast<float>(pu), y = static_cast<float>(pv);
          const float w0 = ((u[1] - x) * (v[2] - y) - (u[2] - x) * (v[1] - y)) / area;
          const float w1 = ((u[2] - x) * (v[0] - y) - (u[0] - x) * (v[2] - y)) / area;
          const float w2 = 1.f - w0 - w1;
          if (w0 < 0 || w1 < 0 || w2 < 0) continue;
          const float z = 1.f / (w0 / P[0].z() + w1 / P[1].z() + w2 / P[2].z());  // perspective-correct
          const std::size_t i = static_cast<std::size_t>(pv) * W + pu;
          if (z < zbuf[i]) {
            zbuf[i] = z;
            label[i] = s.label;
            colour[i] = c;
          }
        }
    }
  }

  Rendering r;
  r.ideal_depth.width = r.depth.width = r.rgb.width = W;
  r.ideal_depth.height = r.depth.height = r.rgb.height = H;
  r.ideal_depth.depth_m.resize(zbuf.size());
  for (std::size_t i = 0; i < zbuf.size(); ++i) r.ideal_depth.depth_m[i] = std::isfinite(zbuf[i]) ? zbuf[i] : 0.f;
  r.labels = label;
  r.rgb.pixels = colour;

  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  const SensorModel& sm = spec.sensor;
  r.depth.depth_m = r.ideal_depth.depth_m;
  if (sm.enabled) {
    const auto& z0 = r.ideal_depth.depth_m;
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * W + u;
        double z = z0[i];
        if (!(z > 0)) continue;
        bool edge = false;
        const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (const auto& d : nb) {
          const int uu = u + d[0], vv = v + d[1];
          if (uu < 0 || vv < 0 || uu >= W || vv >= H) continue;
          const float zn = z0[static_cast<std::size_t>(vv) * W + uu];
          if (!(zn > 0) || std::abs(zn - z) > sm.edge_jump_m) edge = true;
        }
        const double a = U(rng), b = U(rng), g = N(rng);  // drawn for every pixel: a stable stream
        if ((edge && a < sm.p_edge_dropout) || b < sm.p_random_dropout) {
          r.depth.depth_m[i] = 0.f;
          continue;
        }
        const double sigma = sm.noise_a_m + sm.noise_b_per_m * (z - 0.4) * (z - 0.4);
        z += sigma * g;
        if (sm.disparity_bf8 > 0) z = sm.disparity_bf8 / std::round(sm.disparity_bf8 / z);
        r.depth.depth_m[i] = static_cast<float>(std::round(z * 1000.0) / 1000.0);
      }
  }
  for (std::size_t i = 0; i < r.labels.size(); ++i)
    if (!(r.depth.depth_m[i] > 0)) r.labels[i] = 0;  // ground truth only where the sensor saw something
  return r;
}

MultiViewPoses multi_view_poses(const SceneSpec& spec, const MultiViewParams& p, std::uint64_t seed) {
  if (p.views < 1) throw Error(ErrorKind::kUsage, "a multi-view scene needs at least one view");
  float top = 0;
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  for (const auto& o : spec.objects) {
    for (const auto& v : o.mesh_O.vertices) top = std::max(top, (o.X_WO * v).z());
    centre += o.X_WO.translation();
  }
  if (!spec.objects.empty()) centre /= static_cast<float>(spec.objects.size());
  const Eigen::Vector3f target(centre.x(), centre.y(), 0.5f * top);
  Rng rng(seed * 7919 + 17);
  MultiViewPoses out;
  for (int k = 0; k < p.views; ++k) {
    const double el = (p.elevation_deg + (k ? p.elevation_jitter_deg * (2 * uniform01(rng) - 1) : 0.0)) * M_PI / 180;
    const double az = (360.0 * k / p.views + (k ? p.azimuth_jitter_deg * (2 * uniform01(rng) - 1) : 0.0)) * M_PI / 180;
    const Eigen::Vector3f eye =
        target + static_cast<float>(p.distance_m) * Eigen::Vector3f(static_cast<float>(-std::cos(el) * std::cos(az)),
                                                                    static_cast<float>(-std::cos(el) * std::sin(az)),
                                                                    static_cast<float>(std::sin(el)));
    out.X_WC_true.push_back(look_at(eye, target));
    out.X_WC_given.push_back(out.X_WC_true.back().cast<double>());
  }
  auto draw = [&rng](double sigma_m, double sigma_deg) {
    // One draw per declarator: a constructor's arguments are evaluated in an order the
    // language leaves open (GCC right to left, clang left to right), so Vector3d(normal(rng),
    // normal(rng), normal(rng)) gave each compiler other poses. GCC's order, kept: z first.
    const double tz = normal(rng), ty = normal(rng), tx = normal(rng);
    const double rz = normal(rng), ry = normal(rng), rx = normal(rng);
    const Eigen::Vector3d dt(tx, ty, tz), dr(rx, ry, rz);
    Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
    if (dr.norm() > 0)
      D.linear() = Eigen::AngleAxisd(dr.norm() * sigma_deg * M_PI / 180, dr.normalized()).toRotationMatrix();
    D.translation() = sigma_m * dt;
    return D;
  };
  const Eigen::Isometry3d calibration = draw(p.calibration_m, p.calibration_deg);
  for (auto& X : out.X_WC_given) {
    X = X * calibration * draw(p.per_view_m, p.per_view_deg);
  }
  return out;
}

void write_multi_view_scene(const std::string& dir, const SceneSpec& spec, const MultiViewPoses& poses, bool with_pcd) {
  std::filesystem::create_directories(dir);
  std::ostringstream traj;
  traj << "# timestamp tx ty tz qx qy qz qw: the given camera poses X_WC (TUM RGB-D format)\n";
  traj.precision(9);
  for (std::size_t k = 0; k < poses.X_WC_true.size(); ++k) {
    SceneSpec v = spec;
    v.X_WC = poses.X_WC_true[k];
    v.seed = scene_seed(spec.seed, static_cast<int>(k));
    const std::string sub = dir + "/view_" + std::to_string(k);
    write_scene(sub, v, render(v), with_pcd);
    const Eigen::Isometry3d& X = poses.X_WC_given[k];
    std::ostringstream y;
    y.precision(9);
    y << "# the camera pose given with this view (camera optical frame in the world W, metres);\n"
      << "# scene.json's X_WC is the true one\nX_WC:\n";
    for (int i = 0; i < 4; ++i)
      y << "  - [" << X(i, 0) << ", " << X(i, 1) << ", " << X(i, 2) << ", " << X(i, 3) << "]\n";
    write_file_atomically(sub + "/pose.yaml", y.str());
    const Eigen::Quaterniond q(X.linear());
    traj << k << " " << X.translation().x() << " " << X.translation().y() << " " << X.translation().z() << " " << q.x()
         << " " << q.y() << " " << q.z() << " " << q.w() << "\n";
  }
  write_file_atomically(dir + "/trajectory.txt", traj.str());
}

void write_scene(const std::string& dir, const SceneSpec& spec, const Rendering& r, bool with_pcd) {
  std::filesystem::create_directories(dir);
  save_depth_png_mm(dir + "/depth.png", r.depth);
  save_rgb_png(dir + "/rgb.png", r.rgb);
  save_label_png(dir + "/labels.png", r.depth.width, r.depth.height, r.labels);
  save_camera_info_yaml(dir + "/camera_info.yaml", spec.K, "graspga_scenegen");
  if (with_pcd) save_cloud_pcd(dir + "/cloud.pcd", depth_to_cloud(r.depth, spec.K, &r.rgb));
  nlohmann::json j;
  j["generator"] = "graspga scenegen";
  j["seed"] = spec.seed;
  j["frames"] = "W: world, z up, table top at z = 0; C: camera optical frame; metres";
  auto mat = [](const Eigen::Isometry3f& X) {
    nlohmann::json m = nlohmann::json::array();
    for (int i = 0; i < 4; ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (int k = 0; k < 4; ++k) row.push_back(X.matrix()(i, k));
      m.push_back(row);
    }
    return m;
  };
  j["X_WC"] = mat(spec.X_WC);
  const Eigen::Isometry3f X_CW = spec.X_WC.inverse();
  j["table_plane_C"] = {(X_CW.linear() * Eigen::Vector3f::UnitZ()).x(), (X_CW.linear() * Eigen::Vector3f::UnitZ()).y(),
                        (X_CW.linear() * Eigen::Vector3f::UnitZ()).z(),
                        -(X_CW.linear() * Eigen::Vector3f::UnitZ()).dot(X_CW.translation())};
  for (std::size_t k = 0; k < spec.objects.size(); ++k) {
    const auto& o = spec.objects[k];
    TriangleMesh m = o.mesh_O;
    m.transform(X_CW * o.X_WO);
    const std::string file = "object_" + std::to_string(k) + ".obj";
    save_obj(dir + "/" + file, m);
    j["objects"].push_back({{"name", o.name}, {"label", 2 + k}, {"mesh_C", file}, {"X_WO", mat(o.X_WO)}});
  }
  write_file_atomically(dir + "/scene.json", j.dump(2) + '\n');
}

CameraIntrinsics centred_intrinsics(int width, int height, double f) {
  CameraIntrinsics K;
  K.fx = K.fy = f;
  K.cx = 0.5 * (width - 1);
  K.cy = 0.5 * (height - 1);
  K.width = width;
  K.height = height;
  return K;
}

namespace {

void mesh_box(const TriangleMesh& m, Eigen::Vector3f& lo, Eigen::Vector3f& hi) {
  lo = Eigen::Vector3f::Constant(1e9f);
  hi = -lo;
  for (const auto& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
}

}  // namespace

void lay_down(SceneSpec& spec, std::size_t k, float x, float y) {
  Eigen::Vector3f lo, hi;
  mesh_box(spec.objects.at(k).mesh_O, lo, hi);
  const float half_height = 0.5f * (hi.z() - lo.z()), half_width = 0.5f * (hi.y() - lo.y());
  spec.objects[k].X_WO = Eigen::Translation3f(x, y, half_width) *
                         Eigen::AngleAxisf(static_cast<float>(M_PI / 2), Eigen::Vector3f::UnitY()) *
                         Eigen::Translation3f(0, 0, -half_height);
}

void stack_on(SceneSpec& spec, std::size_t upper, std::size_t lower, float yaw_deg) {
  Eigen::Vector3f lo, hi;
  mesh_box(spec.objects.at(lower).mesh_O, lo, hi);
  const Eigen::Isometry3f& below = spec.objects.at(lower).X_WO;
  Eigen::Vector3f top_W = below * Eigen::Vector3f(0.5f * (lo.x() + hi.x()), 0.5f * (lo.y() + hi.y()), hi.z());
  spec.objects.at(upper).X_WO = Eigen::Translation3f(top_W) *
                                Eigen::AngleAxisf(yaw_deg * static_cast<float>(M_PI / 180), Eigen::Vector3f::UnitZ());
}

void look_straight_down(SceneSpec& spec, float x, float y, float height) {
  spec.X_WC = Eigen::Isometry3f::Identity();
  spec.X_WC.linear().col(0) = Eigen::Vector3f::UnitY();
  spec.X_WC.linear().col(1) = Eigen::Vector3f::UnitX();
  spec.X_WC.linear().col(2) = -Eigen::Vector3f::UnitZ();
  spec.X_WC.translation() = Eigen::Vector3f(x, y, height);
}

RgbImage render_still(const std::vector<SceneObject>& objects, const Eigen::Vector3f& target, float distance_m,
                      const CameraIntrinsics& K, float table_m) {
  SceneSpec spec;
  spec.floor_and_wall = false;
  spec.sensor.enabled = false;
  spec.K = K;
  spec.table_size_m = {table_m, table_m};
  spec.objects = objects;
  const Eigen::Vector3f eye = target + distance_m * Eigen::Vector3f(-0.6f, -0.55f, 0.58f).normalized();
  const Eigen::Vector3f z = (target - eye).normalized();
  const Eigen::Vector3f x = z.cross(Eigen::Vector3f::UnitZ()).normalized();
  spec.X_WC.linear().col(0) = x;
  spec.X_WC.linear().col(1) = z.cross(x);
  spec.X_WC.linear().col(2) = z;
  spec.X_WC.translation() = eye;
  const Rendering r = render(spec);
  RgbImage img = r.rgb;
  for (std::size_t i = 0; i < img.pixels.size(); ++i)
    if (r.labels[i] == 0) img.pixels[i] = {255, 255, 255};
  return img;
}

}  // namespace graspga::scenegen
