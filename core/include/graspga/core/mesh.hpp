#pragma once
/// @file
/// A plain triangle mesh, its file formats (OBJ, PLY) and surface-distance metrics.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "graspga/core/cloud.hpp"

namespace graspga {

/// Triangles index `vertices`, counter-clockwise seen from outside (normals point out).
/// Units and frame are the producer's; the project's meshes are in metres.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<int, 3>> triangles;
  std::vector<Rgb8> vertex_colors;  ///< empty or one per vertex

  bool empty() const { return triangles.empty(); }
  double surface_area() const;
  /// Volume by the divergence theorem; meaningful for closed, outward-oriented meshes.
  double signed_volume() const;
  /// Number of edges used by other than exactly two triangles (0 for a closed manifold).
  std::size_t open_edge_count() const;
  void transform(const Eigen::Isometry3f& X);
  /// Appends `other` (indices shifted).
  void append(const TriangleMesh& other);
};

/// Solid of revolution about z from a profile polyline (r, z) that starts and ends on the
/// axis (r = 0). `segments` around the axis. Closed and outward oriented.
TriangleMesh make_revolution(const std::vector<Eigen::Vector2f>& profile_rz, int segments);
/// Closed box, base centred on the origin, standing on z = 0.
TriangleMesh make_box(float sx, float sy, float sz);

/// Writes Wavefront OBJ (v / f lines, 1-based). @throws Error(kOutput).
void save_obj(const std::string& path, const TriangleMesh& mesh);
/// Writes binary little-endian PLY with vertex colours when present. @throws Error(kOutput).
void save_ply(const std::string& path, const TriangleMesh& mesh);
/// Reads the v and f lines of an OBJ file (polygons are fanned into triangles; texture and
/// normal indices are ignored). @throws Error(kBadInput) naming the file and line.
TriangleMesh load_obj(const std::string& path);

/// Reads a mesh by extension: .obj, .stl (binary or ASCII; vertices welded) or .ply (ASCII
/// or binary with a face element). Polygons are fanned into triangles. Counts are checked
/// against the file size before allocating. @throws Error(kBadInput) naming the file.
TriangleMesh load_mesh(const std::string& path);
/// A PLY file's vertices as an unorganized cloud, with their colours (`red green blue`) and
/// normals (`nx ny nz`) when every vertex has them; faces are ignored. The same checked
/// reader as load_mesh (PCL's PLY reader aborts on some malformed files).
Cloud load_ply_cloud(const std::string& path);
/// True when `path` is a PLY file whose header declares faces (a mesh, not a cloud).
bool ply_has_faces(const std::string& path);

/// `n` points on the surface, area-weighted, from a seeded generator.
std::vector<Eigen::Vector3f> sample_surface(const TriangleMesh& mesh, std::size_t n, std::uint64_t seed);

/// The point of triangle abc nearest to p (exact, by Voronoi regions).
Eigen::Vector3f closest_point_on_triangle(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                          const Eigen::Vector3f& c);
/// The point of `mesh`'s surface nearest to p, by brute force over every triangle (NaN for
/// an empty mesh): exact, for one-off queries and as the reference in tests.
Eigen::Vector3f closest_point_on_mesh(const Eigen::Vector3f& p, const TriangleMesh& mesh);
/// Squared distance from a point to a triangle (exact, Ericson's region test).
float point_triangle_distance2(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                               const Eigen::Vector3f& c);

/// Distances from each query point to the nearest point of `mesh`'s surface (metres).
/// Exact; brute force with bounding-sphere culling, O(queries x triangles): for evaluation,
/// not for the planner's hot path.
std::vector<float> distances_to_mesh(const std::vector<Eigen::Vector3f>& queries, const TriangleMesh& mesh);

/// Summary of a set of distances.
struct DistanceStats {
  double mean = 0, median = 0, p90 = 0, max = 0;
  std::size_t count = 0;
};
DistanceStats summarize(std::vector<float> distances);

}  // namespace graspga
