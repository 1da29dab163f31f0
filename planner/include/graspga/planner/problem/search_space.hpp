#pragma once
/// @file
/// The paper's search space (Table I): genes Tx, Ty, Tz (mm, in the object frame O),
/// theta, phi, alpha (rad, axis-angle: the axis at angle theta from O's z, azimuth phi;
/// rotation alpha about it), then one amplitude per eigengrasp. The hand's base pose is
///   X_OB = Translation(T) * Rotation(alpha about axis(theta, phi)) * inverse(X_BA),
/// i.e. the gene pose places the hand's approach frame A.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "graspga/planner/hand/hand_model.hpp"

namespace graspga {

struct GeneBounds {
  std::vector<double> lower, upper;
  std::vector<std::string> names;  ///< "Tx_mm", ..., "EG0"
  std::size_t size() const { return lower.size(); }
};

class SearchSpace {
 public:
  /// The paper's ranges: Tx, Ty in [-250, 250] mm, Tz in [-250, 350] mm, theta in [0, pi],
  /// phi in [-pi, pi], alpha in [0, pi], amplitudes within the hand's limits.
  static SearchSpace paper(const HandModel& hand);
  /// Ranges scaled to the object: Tx, Ty in +-(footprint half-size + reach), Tz in
  /// [0, height + reach] ([-reach, height + reach] without a table), reach = the hand's
  /// largest contact distance from its approach point at the eigengrasp origin (plus 1 cm).
  /// `extent_O_m`: the object's box in O.
  static SearchSpace scaled_to_object(const HandModel& hand, const Eigen::Vector3d& extent_O_m, bool has_table = true);

  const GeneBounds& bounds() const { return bounds_; }
  std::size_t dimension() const { return bounds_.size(); }
  /// Genes 0..5 place the hand (Tx, Ty, Tz, theta, phi, alpha); amplitude k is gene
  /// kPoseGenes + k.
  static constexpr int kPoseGenes = 6;
  int eigengrasp_count() const { return static_cast<int>(bounds_.size()) - kPoseGenes; }
  /// The eigengrasp amplitudes of `genes` (eigengrasp_count() values, no allocation).
  Eigen::Map<const Eigen::VectorXd> amplitudes(const double* genes) const {
    return Eigen::Map<const Eigen::VectorXd>(genes + kPoseGenes, eigengrasp_count());
  }
  /// Base pose (metres) from genes. Does not allocate.
  Eigen::Isometry3d base_pose(const HandModel& hand, const double* genes) const;
  /// Genes for a given approach pose X_OA (metres) and amplitudes (for tests and seeding).
  std::vector<double> genes_for(const Eigen::Isometry3d& X_OA, const Eigen::VectorXd& amplitudes) const;

 private:
  GeneBounds bounds_;
};

/// The hand's reach: the largest distance from the approach point to a virtual contact, at
/// the eigengrasp origin (metres).
double hand_reach_m(const HandModel& hand);

}  // namespace graspga
