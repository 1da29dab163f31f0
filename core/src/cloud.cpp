#include "graspga/core/cloud.hpp"

#include <algorithm>

namespace graspga {

std::size_t Cloud::count_finite() const {
  return static_cast<std::size_t>(
      std::count_if(points.begin(), points.end(), [](const Eigen::Vector3f& p) { return is_finite(p); }));
}

}  // namespace graspga
