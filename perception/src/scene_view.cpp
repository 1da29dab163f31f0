#include "graspga/perception/scene_view.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspga {

namespace {

// The overlay's palette (overlay.cpp), so that an object has one colour in every picture.
const Rgb8 kPalette[] = {{230, 60, 60},  {60, 200, 60},  {240, 200, 40}, {200, 60, 220},
                         {40, 220, 220}, {250, 130, 30}, {140, 90, 250}, {120, 120, 120}};

Rgb8 blend(const Rgb8& a, const Rgb8& b, float t) {
  return {static_cast<std::uint8_t>((1 - t) * a[0] + t * b[0]), static_cast<std::uint8_t>((1 - t) * a[1] + t * b[1]),
          static_cast<std::uint8_t>((1 - t) * a[2] + t * b[2])};
}

/// Each triangle of `meshes` filled by barycentric scan over its pixel box, shaded by its
/// facing, through `put(u, v, z, colour)` (which keeps the nearest).
template <class Put>
void rasterize_meshes(const std::vector<ViewMesh>& meshes, const Eigen::Isometry3f& X_VC, const CameraIntrinsics& K,
                      Put&& put) {
  const int W = K.width > 0 ? K.width : 640, H = K.height > 0 ? K.height : 480;
  for (const auto& vm : meshes) {
    const TriangleMesh& m = vm.mesh_C;
    for (const auto& t : m.triangles) {
      Eigen::Vector3f p[3];
      Eigen::Vector2f q[3];
      bool ok = true;
      for (int k = 0; k < 3; ++k) {
        p[k] = X_VC * m.vertices[static_cast<std::size_t>(t[k])];
        if (p[k].z() < 0.01f) ok = false;
        q[k] = Eigen::Vector2f(static_cast<float>(K.fx) * p[k].x() / p[k].z() + static_cast<float>(K.cx),
                               static_cast<float>(K.fy) * p[k].y() / p[k].z() + static_cast<float>(K.cy));
      }
      if (!ok) continue;
      const Eigen::Vector3f n = (p[1] - p[0]).cross(p[2] - p[0]);
      if (n.norm() < 1e-12f) continue;
      const float facing = std::abs(n.normalized().dot(p[0].normalized()));
      const Rgb8 c = blend(Rgb8{30, 30, 30}, vm.color, 0.35f + 0.65f * facing);
      const float area = (q[1] - q[0]).x() * (q[2] - q[0]).y() - (q[1] - q[0]).y() * (q[2] - q[0]).x();
      if (std::abs(area) < 1e-9f) continue;
      const int u0 = std::max(0, static_cast<int>(std::floor(std::min({q[0].x(), q[1].x(), q[2].x()})))),
                u1 = std::min(W - 1, static_cast<int>(std::ceil(std::max({q[0].x(), q[1].x(), q[2].x()})))),
                v0 = std::max(0, static_cast<int>(std::floor(std::min({q[0].y(), q[1].y(), q[2].y()})))),
                v1 = std::min(H - 1, static_cast<int>(std::ceil(std::max({q[0].y(), q[1].y(), q[2].y()}))));
      for (int v = v0; v <= v1; ++v)
        for (int u = u0; u <= u1; ++u) {
          const Eigen::Vector2f s(static_cast<float>(u) + 0.5f, static_cast<float>(v) + 0.5f);
          const float w0 = ((q[1] - s).x() * (q[2] - s).y() - (q[1] - s).y() * (q[2] - s).x()) / area;
          const float w1 = ((q[2] - s).x() * (q[0] - s).y() - (q[2] - s).y() * (q[0] - s).x()) / area;
          const float w2 = 1 - w0 - w1;
          if (w0 < 0 || w1 < 0 || w2 < 0) continue;
          put(u, v, w0 * p[0].z() + w1 * p[1].z() + w2 * p[2].z(), c);
        }
    }
  }
}

}  // namespace

Rgb8 label_color(std::uint16_t label, const Rgb8& base, int target_id) {
  if (label == 1) return blend(base, Rgb8{40, 90, 230}, 0.45f);
  if (label >= 2) return blend(base, kPalette[(label - 2) % 8], label - 2 == target_id ? 0.85f : 0.6f);
  return base;
}

Rgb8 object_color(int id) { return kPalette[id % 8]; }

Eigen::Isometry3f view_camera(const Eigen::Vector3f& target, const Eigen::Vector3f& up_in, bool from_origin,
                              float distance_m) {
  const Eigen::Vector3f up = up_in.norm() > 0 ? Eigen::Vector3f(up_in.normalized()) : Eigen::Vector3f::UnitZ();
  Eigen::Vector3f back;  // from the target towards the eye
  if (from_origin && target.norm() > 1e-3f) {
    back = -target.normalized();
  } else {
    Eigen::Vector3f side = -target - up * up.dot(-target);  // horizontal, towards the origin
    if (side.norm() < 1e-3f)
      side = std::abs(up.x()) < 0.9f ? up.cross(Eigen::Vector3f::UnitX()) : up.cross(Eigen::Vector3f::UnitY());
    back = (std::cos(0.61f) * up + std::sin(0.61f) * side.normalized()).normalized();  // 35 deg from the vertical
  }
  const Eigen::Vector3f z = -back;
  Eigen::Vector3f x = z.cross(up);  // image x to the right, image y = z x x down (along -up)
  if (x.norm() < 1e-3f) x = z.cross(Eigen::Vector3f::UnitX());
  x.normalize();
  Eigen::Isometry3f X = Eigen::Isometry3f::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = z.cross(x);
  X.linear().col(2) = z;
  X.translation() = target + distance_m * back;
  return X;
}

RgbImage render_scene_view(const Cloud& cloud, const std::vector<std::uint16_t>& labels, int target_id,
                           const std::vector<ViewMesh>& meshes, const Eigen::Isometry3f& X_CV,
                           const CameraIntrinsics& K) {
  const int W = K.width > 0 ? K.width : 640, H = K.height > 0 ? K.height : 480;
  RgbImage img;
  img.width = W;
  img.height = H;
  img.pixels.assign(static_cast<std::size_t>(W) * H, Rgb8{255, 255, 255});
  std::vector<float> zbuf(img.pixels.size(), std::numeric_limits<float>::infinity());
  const Eigen::Isometry3f X_VC = X_CV.inverse();
  auto put = [&](int u, int v, float z, const Rgb8& c) {
    if (u < 0 || v < 0 || u >= W || v >= H) return;
    const std::size_t i = static_cast<std::size_t>(v) * W + u;
    if (z < zbuf[i]) {
      zbuf[i] = z;
      img.pixels[i] = c;
    }
  };
  rasterize_meshes(meshes, X_VC, K, put);
  // Points, 3 x 3 squares, behind the meshes where they are behind them.
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& pc = cloud.points[i];
    if (!is_finite(pc)) continue;
    const Eigen::Vector3f p = X_VC * pc;
    if (p.z() < 0.01f) continue;
    const int u = static_cast<int>(std::lround(K.fx * p.x() / p.z() + K.cx)),
              v = static_cast<int>(std::lround(K.fy * p.y() / p.z() + K.cy));
    const std::uint16_t l = i < labels.size() ? labels[i] : 0;
    const Rgb8 c = label_color(l, cloud.has_colors() ? cloud.colors[i] : Rgb8{150, 150, 150}, target_id);
    for (int dv = -1; dv <= 1; ++dv)
      for (int du = -1; du <= 1; ++du) put(u + du, v + dv, p.z() + 0.002f, c);  // meshes win ties
  }
  return img;
}

void draw_meshes(RgbImage& img, const std::vector<ViewMesh>& meshes, const Eigen::Isometry3f& X_CV,
                 const CameraIntrinsics& K) {
  CameraIntrinsics k = K;
  k.width = img.width;
  k.height = img.height;
  std::vector<float> zbuf(img.pixels.size(), std::numeric_limits<float>::infinity());
  auto put = [&](int u, int v, float z, const Rgb8& c) {
    if (u < 0 || v < 0 || u >= img.width || v >= img.height) return;
    const std::size_t i = static_cast<std::size_t>(v) * img.width + u;
    if (z < zbuf[i]) {
      zbuf[i] = z;
      img.pixels[i] = c;
    }
  };
  rasterize_meshes(meshes, X_CV.inverse(), k, put);
}

}  // namespace graspga
