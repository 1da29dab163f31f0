#include "graspga/perception/preprocess.hpp"

#include <pcl/console/print.h>
#include <pcl/filters/voxel_grid.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "graspga/core/error.hpp"
#include "pcl_bridge.hpp"

namespace graspga {
namespace detail {
namespace {

/// Points bucketed by grid cell: a dense array over the bounding box when it is small
/// (the objects above a table), a hash map otherwise.
class CellIndex {
 public:
  CellIndex(const PclCloud& in, float cell) : cell_(cell) {
    lo_ = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
    Eigen::Vector3f hi = -lo_;
    for (const auto& p : in) {
      lo_ = lo_.cwiseMin(p.getVector3fMap());
      hi = hi.cwiseMax(p.getVector3fMap());
    }
    dims_ = ((hi - lo_) / cell_).array().floor().cast<int>() + 1;
    const std::int64_t total = std::int64_t(dims_.x()) * dims_.y() * dims_.z();
    dense_ = total <= (std::int64_t(1) << 22);
    const std::size_t n = in.size();
    std::vector<std::int64_t> key(n);
    for (std::size_t i = 0; i < n; ++i) key[i] = linear(coords(in[i]));
    order_.resize(n);
    for (std::size_t i = 0; i < n; ++i) order_[i] = static_cast<int>(i);
    std::sort(order_.begin(), order_.end(),
              [&](int a, int b) { return key[a] < key[b] || (key[a] == key[b] && a < b); });
    if (dense_) start_.assign(static_cast<std::size_t>(total), 0);
    for (std::size_t b = 0; b < n;) {
      std::size_t e = b;
      while (e < n && key[order_[e]] == key[order_[b]]) ++e;
      if (dense_) {
        start_[static_cast<std::size_t>(key[order_[b]])] = static_cast<int>(b);
      } else {
        hash_[key[order_[b]]] = {static_cast<int>(b), static_cast<int>(e)};
      }
      b = e;
    }
    if (dense_) {  // end 0 marks an empty cell (an occupied one ends at >= 1)
      ends_.assign(static_cast<std::size_t>(total), 0);
      for (std::size_t b = 0; b < n;) {
        std::size_t e = b;
        while (e < n && key[order_[e]] == key[order_[b]]) ++e;
        ends_[static_cast<std::size_t>(key[order_[b]])] = static_cast<int>(e);
        b = e;
      }
    }
  }
  Eigen::Vector3i coords(const pcl::PointXYZ& p) const {
    return ((p.getVector3fMap() - lo_) / cell_).array().floor().cast<int>();
  }
  /// The input indices in cell c (empty outside the box).
  std::pair<const int*, const int*> cell(const Eigen::Vector3i& c) const {
    if ((c.array() < 0).any() || (c.array() >= dims_.array()).any()) return {nullptr, nullptr};
    const std::int64_t k = linear(c);
    if (dense_) {
      const int e = ends_[static_cast<std::size_t>(k)];
      if (e == 0) return {nullptr, nullptr};
      return {order_.data() + start_[static_cast<std::size_t>(k)], order_.data() + e};
    }
    auto it = hash_.find(k);
    if (it == hash_.end()) return {nullptr, nullptr};
    return {order_.data() + it->second.first, order_.data() + it->second.second};
  }

 private:
  std::int64_t linear(const Eigen::Vector3i& c) const {
    return (std::int64_t(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x();
  }
  float cell_;
  Eigen::Vector3f lo_;
  Eigen::Vector3i dims_;
  bool dense_ = false;
  std::vector<int> order_, start_, ends_;
  std::unordered_map<std::int64_t, std::pair<int, int>> hash_;
};

}  // namespace

/// Statistical outlier removal (Rusu et al. 2008): a point whose mean distance to its k
/// nearest neighbours exceeds mean + mul * stddev over the cloud is dropped. The rule of
/// pcl::StatisticalOutlierRemoval, with the neighbours taken from the 5 x 5 x 5 cells
/// around the point (cell = the voxel leaf): on voxelized data that holds the k <= 16
/// nearest, and it runs in linear time (PCL's KD-tree version took 280 ms on a 640x480
/// frame; see docs/perception.md). A point with no neighbour there is dropped.
PclCloud::Ptr statistical_outlier_removal(const PclCloud& in, int k, double mul, float cell) {
  const std::size_t n = in.size();
  auto out = std::make_shared<PclCloud>();
  if (n == 0) return out;
  const CellIndex index(in, cell);
  std::vector<float> mean_dist(n, std::numeric_limits<float>::infinity());
  std::vector<float> d2;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = in[i];
    const Eigen::Vector3i c = index.coords(p);
    d2.clear();
    for (int dz = -2; dz <= 2; ++dz)
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const auto [b, e] = index.cell(c + Eigen::Vector3i(dx, dy, dz));
          for (const int* q = b; q != e; ++q) {
            if (*q == static_cast<int>(i)) continue;
            const float ex = in[*q].x - p.x, ey = in[*q].y - p.y, ez = in[*q].z - p.z;
            d2.push_back(ex * ex + ey * ey + ez * ez);
          }
        }
    const std::size_t m = std::min<std::size_t>(static_cast<std::size_t>(k), d2.size());
    if (m == 0) continue;
    std::partial_sort(d2.begin(), d2.begin() + static_cast<std::ptrdiff_t>(m), d2.end());
    double s = 0;
    for (std::size_t j = 0; j < m; ++j) s += std::sqrt(d2[j]);
    mean_dist[i] = static_cast<float>(s / static_cast<double>(m));
  }
  double sum = 0, sum2 = 0;
  std::size_t valid = 0;
  for (float d : mean_dist)
    if (std::isfinite(d)) {
      sum += d;
      sum2 += double(d) * d;
      ++valid;
    }
  if (valid == 0) return out;
  const double mean = sum / static_cast<double>(valid);
  const double var = std::max(0.0, sum2 / static_cast<double>(valid) - mean * mean);
  const double limit = mean + mul * std::sqrt(var);
  out->reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (mean_dist[i] <= limit) out->push_back(in[i]);
  return out;
}

PclCloud::Ptr preprocess_pcl(const Cloud& input, const PreprocessParams& params) {
  auto cloud = std::make_shared<PclCloud>();
  cloud->reserve(input.size());
  const bool box = params.crop_box_enabled();
  const float max_r2 = static_cast<float>(params.max_range_m * params.max_range_m);
  std::size_t finite = 0;
  for (const auto& p : input.points) {
    if (!is_finite(p)) continue;
    ++finite;
    if (params.max_range_m > 0 && p.squaredNorm() > max_r2) continue;
    if (box && ((p.array() < params.crop_min_m.array()).any() || (p.array() > params.crop_max_m.array()).any()))
      continue;
    cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  if (finite == 0)
    throw Error(ErrorKind::kEmptyCloud,
                "the cloud has no finite point (" + std::to_string(input.size()) + " points, all NaN or infinite)");
  if (cloud->empty())
    throw Error(ErrorKind::kEmptyCloud, "no point left after the workspace crop (" + std::to_string(finite) +
                                            " finite points, none within --max-range " +
                                            std::to_string(params.max_range_m) + " m / the crop box)");
  if (params.voxel_leaf_m > 0) {
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    const float leaf = static_cast<float>(params.voxel_leaf_m);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.setInputCloud(cloud);
    auto down = std::make_shared<PclCloud>();
    grid.filter(*down);
    cloud = down;
  }
  if (params.sor_mean_k > 0 && static_cast<int>(cloud->size()) > params.sor_mean_k) {
    const double cell = params.voxel_leaf_m > 0 ? params.voxel_leaf_m : 0.01;
    cloud = statistical_outlier_removal(*cloud, params.sor_mean_k, params.sor_stddev_mul, static_cast<float>(cell));
  }
  if (cloud->empty()) throw Error(ErrorKind::kEmptyCloud, "no point left after outlier removal");
  return cloud;
}

}  // namespace detail

Cloud preprocess(const Cloud& input, const PreprocessParams& params) {
  return detail::to_cloud(*detail::preprocess_pcl(input, params));
}

}  // namespace graspga
