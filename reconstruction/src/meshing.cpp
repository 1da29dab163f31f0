#include "meshing.hpp"

#include <pcl/PolygonMesh.h>
#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/convex_hull.h>
#include <pcl/surface/gp3.h>
#include <pcl/surface/poisson.h>

namespace graspga::detail {
namespace {

void orient_outward(TriangleMesh& m) {
  // Convex-hull facets from qhull carry no consistent winding: orient each against the
  // centroid (valid because the hull is convex).
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  for (const auto& v : m.vertices) c += v;
  c /= static_cast<float>(std::max<std::size_t>(1, m.vertices.size()));
  for (auto& t : m.triangles) {
    const Eigen::Vector3f& a = m.vertices[t[0]];
    const Eigen::Vector3f n = (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a);
    if (n.dot(a - c) < 0) std::swap(t[1], t[2]);
  }
}

void add_polygons(TriangleMesh& m, const std::vector<pcl::Vertices>& polygons) {
  for (const auto& poly : polygons)
    for (std::size_t k = 2; k < poly.vertices.size(); ++k)
      m.triangles.push_back({static_cast<int>(poly.vertices[0]), static_cast<int>(poly.vertices[k - 1]),
                             static_cast<int>(poly.vertices[k])});
}

}  // namespace

TriangleMesh mesh_points(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& normals,
                         MeshMethod method, const ReconstructionParams& params, std::vector<int>* vertex_source) {
  pcl::console::VERBOSITY_LEVEL old = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  TriangleMesh m;
  if (vertex_source) vertex_source->clear();
  if (method == MeshMethod::kConvexHull) {
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    for (const auto& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    pcl::ConvexHull<pcl::PointXYZ> hull;
    hull.setDimension(3);
    hull.setInputCloud(cloud);
    pcl::PointCloud<pcl::PointXYZ> hull_pts;
    std::vector<pcl::Vertices> polygons;
    hull.reconstruct(hull_pts, polygons);
    if (hull_pts.size() >= 4 && !polygons.empty()) {
      for (const auto& q : hull_pts) m.vertices.emplace_back(q.x, q.y, q.z);
      add_polygons(m, polygons);
      orient_outward(m);
      if (vertex_source) {
        pcl::PointIndices idx;
        hull.getHullPointIndices(idx);
        vertex_source->assign(idx.indices.begin(), idx.indices.end());
        if (vertex_source->size() != m.vertices.size()) vertex_source->assign(m.vertices.size(), -1);
      }
    }
  } else {
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointNormal>>();
    for (std::size_t i = 0; i < points.size(); ++i) {
      pcl::PointNormal q;
      q.x = points[i].x();
      q.y = points[i].y();
      q.z = points[i].z();
      q.normal_x = normals[i].x();
      q.normal_y = normals[i].y();
      q.normal_z = normals[i].z();
      cloud->push_back(q);
    }
    pcl::PolygonMesh pm;
    if (method == MeshMethod::kPoisson) {
      pcl::Poisson<pcl::PointNormal> poisson;
      poisson.setDepth(params.poisson_depth);
      poisson.setInputCloud(cloud);
      poisson.reconstruct(pm);
    } else {
      auto tree = std::make_shared<pcl::search::KdTree<pcl::PointNormal>>();
      tree->setInputCloud(cloud);
      pcl::GreedyProjectionTriangulation<pcl::PointNormal> gp3;
      gp3.setSearchRadius(0.025);
      gp3.setMu(2.5);
      gp3.setMaximumNearestNeighbors(100);
      gp3.setMaximumSurfaceAngle(M_PI / 4);
      gp3.setMinimumAngle(M_PI / 18);
      gp3.setMaximumAngle(2 * M_PI / 3);
      gp3.setNormalConsistency(false);
      gp3.setInputCloud(cloud);
      gp3.setSearchMethod(tree);
      gp3.reconstruct(pm);
    }
    pcl::PointCloud<pcl::PointXYZ> verts;
    pcl::fromPCLPointCloud2(pm.cloud, verts);
    for (const auto& q : verts) m.vertices.emplace_back(q.x, q.y, q.z);
    add_polygons(m, pm.polygons);
    if (vertex_source) {
      if (method == MeshMethod::kGreedy && m.vertices.size() == points.size()) {
        vertex_source->resize(points.size());
        for (std::size_t i = 0; i < points.size(); ++i) (*vertex_source)[i] = static_cast<int>(i);
      } else {
        vertex_source->assign(m.vertices.size(), -1);
      }
    }
    if (method == MeshMethod::kPoisson && m.signed_volume() < 0)
      for (auto& t : m.triangles) std::swap(t[1], t[2]);
  }
  pcl::console::setVerbosityLevel(old);
  return m;
}

}  // namespace graspga::detail
