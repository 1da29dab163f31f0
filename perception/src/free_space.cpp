#include "graspga/perception/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace graspga {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

/// Direction bins of a point seen from the origin: two angles (about y, about x), so that a
/// bin is about `bin` wide whichever way the sensor looked.
Eigen::Vector2i direction_bin(const Eigen::Vector3f& p, float bin) {
  const float r_xz = std::hypot(p.x(), p.z());
  return Eigen::Vector2i(static_cast<int>(std::floor(std::atan2(p.x(), p.z()) / bin)),
                         static_cast<int>(std::floor(std::atan2(p.y(), r_xz) / bin)));
}

}  // namespace

FreeSpace FreeSpace::from_input(const Cloud& cloud, const std::optional<CameraIntrinsics>& K, float bin_rad) {
  FreeSpace f;
  if (cloud.organized()) {
    if (!K || !K->valid()) {
      f.why_ = "an organized cloud without intrinsics";
      return f;
    }
    f.kind_ = Kind::kPixels;
    f.why_ = "pixels";
    f.K_ = *K;
    f.width_ = cloud.width;
    f.height_ = cloud.height;
    f.depth_.assign(cloud.points.size(), kInf);
    for (std::size_t i = 0; i < cloud.points.size(); ++i)
      if (is_finite(cloud.points[i]) && cloud.points[i].z() > 0) f.depth_[i] = cloud.points[i].z();
    return f;
  }
  // Unorganized: one sensor at the origin sees one surface per direction. Count the points
  // that lie well behind the nearest point of their bin: a cloud merged from several views,
  // or a scan in a world frame whose origin is not the sensor, has many.
  f.bin_ = bin_rad;
  std::size_t finite = 0;
  for (const auto& p : cloud.points) {
    if (!is_finite(p) || p.norm() < 1e-6f) continue;
    ++finite;
    const Eigen::Vector2i b = direction_bin(p, bin_rad);
    auto [it, inserted] = f.range_.emplace(f.key(b.x(), b.y()), p.norm());
    if (!inserted) it->second = std::min(it->second, p.norm());
  }
  std::size_t hidden = 0;
  for (const auto& p : cloud.points) {
    if (!is_finite(p) || p.norm() < 1e-6f) continue;
    const Eigen::Vector2i b = direction_bin(p, bin_rad);
    hidden += p.norm() > f.range_.at(f.key(b.x(), b.y())) + 0.03f;
  }
  if (finite < 100 || static_cast<double>(hidden) > 0.1 * static_cast<double>(finite)) {
    f.range_.clear();
    f.why_ = finite < 100
                 ? "too few points"
                 : std::to_string(static_cast<int>(100.0 * static_cast<double>(hidden) / static_cast<double>(finite))) +
                       "% of the points lie behind others as seen from the origin: not one sensor's view "
                       "from its origin (merged views, or a world frame)";
    return f;
  }
  f.kind_ = Kind::kDirections;
  f.why_ = "directions";
  return f;
}

FreeSpace FreeSpace::combine(std::vector<FreeSpace> views, const std::vector<Eigen::Isometry3f>& X_CF) {
  FreeSpace f;
  if (views.size() != X_CF.size()) throw std::invalid_argument("FreeSpace::combine: one pose per view");
  f.kind_ = Kind::kViews;
  f.why_ = std::to_string(views.size()) + " views (";
  for (std::size_t k = 0; k < views.size(); ++k) f.why_ += (k ? ", " : "") + views[k].why();
  f.why_ += ")";
  f.views_ = std::move(views);
  f.X_CF_ = X_CF;
  return f;
}

bool FreeSpace::known() const {
  if (kind_ != Kind::kViews) return kind_ != Kind::kNone;
  for (const auto& v : views_)
    if (v.known()) return true;
  return false;
}

float FreeSpace::nearest_surface(const Eigen::Vector3f& p, float& own) const {
  switch (kind_) {
    case Kind::kNone:
    case Kind::kViews:
      return kInf;
    case Kind::kPixels: {
      own = p.z();
      const auto uv = project(K_, p);
      if (!uv) return kInf;
      const int u0 = static_cast<int>(std::lround(uv->x())), v0 = static_cast<int>(std::lround(uv->y()));
      if (u0 < 1 || v0 < 1 || u0 >= width_ - 1 || v0 >= height_ - 1) return kInf;  // outside what was seen
      // A missing pixel (a dropout at a depth edge, a dark surface) says nothing.
      if (depth_[static_cast<std::size_t>(v0) * width_ + u0] == kInf) return kInf;
      float nearest = kInf;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du)
          nearest = std::min(nearest, depth_[static_cast<std::size_t>(v0 + dv) * width_ + (u0 + du)]);
      return nearest;
    }
    case Kind::kDirections: {
      own = p.norm();
      const Eigen::Vector2i b = direction_bin(p, bin_);
      float nearest = kInf;
      for (int db = -1; db <= 1; ++db)
        for (int da = -1; da <= 1; ++da) {
          auto it = range_.find(key(b.x() + da, b.y() + db));
          if (it == range_.end()) return kInf;  // a gap next to it: not known to be empty
          nearest = std::min(nearest, it->second);
        }
      return nearest;
    }
  }
  return kInf;
}

bool FreeSpace::seen_through(const Eigen::Vector3f& p, float tol) const {
  if (!is_finite(p)) return false;
  if (kind_ == Kind::kViews) {
    for (std::size_t k = 0; k < views_.size(); ++k)
      if (views_[k].seen_through(X_CF_[k] * p, tol)) return true;
    return false;
  }
  float own = 0;
  const float nearest = nearest_surface(p, own);
  return nearest < kInf && own < nearest - tol;
}

float FreeSpace::clearance(const Eigen::Vector3f& p) const {
  if (!is_finite(p)) return -kInf;
  if (kind_ == Kind::kViews) {
    float c = -kInf;
    for (std::size_t k = 0; k < views_.size(); ++k) c = std::max(c, views_[k].clearance(X_CF_[k] * p));
    return c;
  }
  float own = 0;
  const float nearest = nearest_surface(p, own);
  return nearest < kInf ? nearest - own : -kInf;
}

}  // namespace graspga
