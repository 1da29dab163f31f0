#pragma once
/// @file
/// What one view saw to be empty. A depth sensor that measured a surface along a ray saw the
/// space in front of it empty: a completed (inferred) point that lies there contradicts the
/// observation and must go (free-space carving). Camera optical frame, metres; the sensor at
/// the origin.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "graspga/core/cloud.hpp"
#include "graspga/perception/camera.hpp"

namespace graspga {

class FreeSpace {
 public:
  /// Nothing known: seen_through() is always false.
  FreeSpace() = default;
  /// From the input as loaded. An organized cloud with intrinsics: each point is projected to
  /// its pixel, and the nearest depth measured in the 3 x 3 pixels around it is what the
  /// sensor saw along that ray. An unorganized cloud: the same over viewing directions from
  /// the origin in bins of `bin_rad`, but only when the cloud looks like one sensor's view
  /// from its origin (few points hidden behind others, as a merged or world-frame cloud has);
  /// otherwise nothing is known and why() says so.
  static FreeSpace from_input(const Cloud& cloud, const std::optional<CameraIntrinsics>& K, float bin_rad = 0.004f);

  /// Several views: what any of them saw empty, queried in a frame F; `X_CF[k]` maps F into
  /// view k's camera frame. Views that know nothing are kept (their why() is reported).
  static FreeSpace combine(std::vector<FreeSpace> views, const std::vector<Eigen::Isometry3f>& X_CF);

  /// True when the sensor measured a surface more than `tol_m` behind `p_C` along its ray:
  /// it saw through `p_C`. False where nothing was measured (missing depth, outside the view).
  bool seen_through(const Eigen::Vector3f& p_C, float tol_m) const;
  /// How far in front of the measured surface `p_C` lies along its ray (the largest over
  /// several views), metres: seen_through(p, tol) is clearance(p) > tol; -infinity where
  /// nothing was measured.
  float clearance(const Eigen::Vector3f& p_C) const;
  bool known() const;
  /// "pixels", "directions", "N views (pixels, ...)", or why nothing is known.
  const std::string& why() const { return why_; }

 private:
  enum class Kind { kNone, kPixels, kDirections, kViews };
  /// One view's nearest measured surface around p's ray (+inf where none), and p's own depth
  /// or range in `own`.
  float nearest_surface(const Eigen::Vector3f& p, float& own) const;
  Kind kind_ = Kind::kNone;
  std::string why_ = "no input";
  // kPixels
  CameraIntrinsics K_;
  int width_ = 0, height_ = 0;
  std::vector<float> depth_;  ///< z per pixel, +inf where missing
  // kDirections
  float bin_ = 0.004f;
  std::unordered_map<std::int64_t, float> range_;  ///< nearest range per direction bin
  // kViews
  std::vector<FreeSpace> views_;
  std::vector<Eigen::Isometry3f> X_CF_;
  /// The two bin indices packed into one key (shifted as unsigned: a left shift of a negative
  /// value is undefined before C++20; UBSan found it). Same keys as before on two's complement.
  std::int64_t key(int a, int b) const {
    return static_cast<std::int64_t>((static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
                                     static_cast<std::uint32_t>(b));
  }
};

}  // namespace graspga
