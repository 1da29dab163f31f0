// The PCL class templates the perception code uses from PCL's features and segmentation
// libraries, instantiated here from PCL's own implementation headers so that those two
// libraries (and the thousands of symbols the loader resolves in them at every start, about
// 40 ms: docs/benchmarks.md) are not linked. The classes are PCL's; only where they are
// compiled changes. The plane RANSAC, whose SACSegmentation would instantiate every sample
// consensus model (minutes to compile), runs on the sample_consensus library instead
// (ransac_plane() below, as SACSegmentation::segment runs it).
// What those classes use from the libraries still linked (search, kdtree, sample
// consensus) is included first, without their implementations: it stays in those libraries.
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_perpendicular_plane.h>
#include <pcl/sample_consensus/sac_model_plane.h>
#include <pcl/search/kdtree.h>
#include <pcl/search/organized.h>
#include <pcl/search/search.h>
// The sample consensus classes are the library's own instances, vtables and deleting
// destructors included: PCL's ProjectInliers allocates these models with the library's
// aligned operator new, and an implicit copy compiled here (C++17, no Eigen aligned new)
// would free them with the plain one (ASan: alloc-dealloc mismatch).
extern template class pcl::SampleConsensusModel<pcl::PointXYZ>;
extern template class pcl::SampleConsensusModelPlane<pcl::PointXYZ>;
extern template class pcl::SampleConsensusModelPerpendicularPlane<pcl::PointXYZ>;
extern template class pcl::SampleConsensus<pcl::PointXYZ>;
extern template class pcl::RandomSampleConsensus<pcl::PointXYZ>;
#define PCL_NO_PRECOMPILE
#include <pcl/features/normal_3d.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/extract_polygonal_prism_data.h>
#undef PCL_NO_PRECOMPILE

#include <numeric>

#include "pcl_bridge.hpp"

template class pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal>;
template class pcl::EuclideanClusterExtraction<pcl::PointXYZ>;
template class pcl::ExtractPolygonalPrismData<pcl::PointXYZ>;

namespace graspga::detail {

bool ransac_plane(const PclCloud::ConstPtr& cloud, const PlaneRansac& p, pcl::Indices& inliers,
                  Eigen::Vector4f& coefficients) {
  inliers.clear();
  if (!cloud || cloud->empty()) return false;
  pcl::Indices all(cloud->size());
  std::iota(all.begin(), all.end(), 0);
  // The model and the RANSAC seeded with PCL's constants (random = false): deterministic.
  pcl::SampleConsensusModel<pcl::PointXYZ>::Ptr model;
  if (p.axis) {
    auto perpendicular =
        std::make_shared<pcl::SampleConsensusModelPerpendicularPlane<pcl::PointXYZ>>(cloud, all, false);
    perpendicular->setAxis(*p.axis);
    if (p.eps_angle_rad != 0.0) perpendicular->setEpsAngle(p.eps_angle_rad);
    model = perpendicular;
  } else {
    model = std::make_shared<pcl::SampleConsensusModelPlane<pcl::PointXYZ>>(cloud, all, false);
  }
  pcl::RandomSampleConsensus<pcl::PointXYZ> sac(model, p.threshold_m);
  sac.setMaxIterations(p.max_iterations);
  if (!sac.computeModel(0)) return false;
  sac.getInliers(inliers);
  Eigen::VectorXf coeff(model->getModelSize());
  sac.getModelCoefficients(coeff);
  if (coeff.size() != 4) return false;
  if (p.optimize) {  // refitted to the inliers, which are then selected again
    Eigen::VectorXf refined(model->getModelSize());
    model->optimizeModelCoefficients(inliers, coeff, refined);
    model->selectWithinDistance(refined, p.threshold_m, inliers);
    coeff = refined;
  }
  coefficients = coeff.head<4>();
  return true;
}

}  // namespace graspga::detail
