#include <gtest/gtest.h>

#include <random>

#include "graspga/core/mesh.hpp"
#include "graspga/evaluation/scenegen.hpp"
#include "test_support.hpp"

namespace graspga {
namespace {

TEST(Mesh, BoxIsClosedWithItsVolume) {
  const TriangleMesh box = scenegen::make_box(0.2f, 0.1f, 0.05f);
  EXPECT_EQ(box.open_edge_count(), 0u);
  EXPECT_NEAR(box.signed_volume(), 0.2 * 0.1 * 0.05, 1e-9);
  EXPECT_NEAR(box.surface_area(), 2 * (0.02 + 0.01 + 0.005), 1e-7);
}

TEST(Mesh, RevolvedObjectsAreClosedAndOutward) {
  for (const auto& name : scenegen::sample_object_names()) {
    const TriangleMesh m = scenegen::make_sample_object(name);
    EXPECT_EQ(m.open_edge_count(), 0u) << name;
    EXPECT_GT(m.signed_volume(), 0) << name;
  }
  // A cylinder r = 0.05, h = 0.1: volume close to pi r^2 h with 64 segments.
  const TriangleMesh cyl = scenegen::make_revolution({{0, 0}, {0.05f, 0}, {0.05f, 0.1f}, {0, 0.1f}}, 64);
  EXPECT_NEAR(cyl.signed_volume(), M_PI * 0.05 * 0.05 * 0.1, 0.002 * M_PI * 0.05 * 0.05 * 0.1 * 2);
}

TEST(Mesh, PointTriangleDistanceMatchesDenseSampling) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> U(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3f a(U(rng), U(rng), U(rng)), b(U(rng), U(rng), U(rng)), c(U(rng), U(rng), U(rng));
    const Eigen::Vector3f p(2 * U(rng), 2 * U(rng), 2 * U(rng));
    float brute = 1e9f;
    const int N = 200;
    for (int i = 0; i <= N; ++i)
      for (int j = 0; i + j <= N; ++j) {
        const Eigen::Vector3f q = a + (b - a) * (float(i) / N) + (c - a) * (float(j) / N);
        brute = std::min(brute, (p - q).squaredNorm());
      }
    const float exact = point_triangle_distance2(p, a, b, c);
    EXPECT_LE(exact, brute + 1e-6f);
    EXPECT_NEAR(std::sqrt(exact), std::sqrt(brute), 0.02f);
  }
}

TEST(Mesh, DistancesToABox) {
  const TriangleMesh box = scenegen::make_box(0.2f, 0.2f, 0.2f);  // x,y in [-0.1,0.1], z in [0,0.2]
  const auto d = distances_to_mesh({{0, 0, 0.5f}, {0, 0, 0.1f}, {0.3f, 0, 0.1f}}, box);
  EXPECT_NEAR(d[0], 0.3f, 1e-6);
  EXPECT_NEAR(d[1], 0.1f, 1e-6);  // inside: distance to the surface
  EXPECT_NEAR(d[2], 0.2f, 1e-6);
  const auto samples = sample_surface(box, 1000, 1);
  ASSERT_EQ(samples.size(), 1000u);
  const DistanceStats s = summarize(distances_to_mesh(samples, box));
  EXPECT_LT(s.max, 1e-5);
}

TEST(Mesh, ObjAndPlyFilesRoundTrip) {
  const std::string dir = test::temp_dir("mesh_io");
  TriangleMesh m = scenegen::make_sample_object("bottle");
  save_obj(dir + "/m.obj", m);
  const TriangleMesh r = load_obj(dir + "/m.obj");
  ASSERT_EQ(r.vertices.size(), m.vertices.size());
  ASSERT_EQ(r.triangles, m.triangles);
  EXPECT_NEAR(r.signed_volume(), m.signed_volume(), 1e-8);
  save_ply(dir + "/m.ply", m);
  EXPECT_GT(std::filesystem::file_size(dir + "/m.ply"), m.vertices.size() * 12);
}

TEST(Mesh, ReadsTheYcbMeshes) {
  const std::string dir = test::shared_data() + "/ycb/mustard_bottle";
  GRASPGA_REQUIRE_FILE(dir);
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".obj") continue;
    const TriangleMesh m = load_obj(e.path().string());
    EXPECT_GT(m.vertices.size(), 1000u);
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
    for (const auto& v : m.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    EXPECT_NEAR((hi - lo).maxCoeff(), 0.19f, 0.03f);  // the mustard bottle is about 19 cm tall
  }
}

}  // namespace
}  // namespace graspga
