#pragma once
/// @file
/// A picture of a scene for inputs no overlay can be drawn on (an unorganized cloud, a cloud
/// without intrinsics, a mesh): the points and meshes seen by a virtual pinhole camera,
/// z-buffered, on a white background. Input frame C, metres.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "graspga/core/cloud.hpp"
#include "graspga/core/image.hpp"
#include "graspga/core/mesh.hpp"
#include "graspga/perception/camera.hpp"

namespace graspga {

struct ViewMesh {
  TriangleMesh mesh_C;
  Rgb8 color{200, 200, 200};
};

/// A point's colour in the pictures of a segmentation: `base` (its own colour, or grey) tinted
/// blue on the table (label 1), in its object's colour on object label - 2 (more strongly
/// on `target_id`), as it is (label 0).
Rgb8 label_color(std::uint16_t label, const Rgb8& base, int target_id);
/// Object `id`'s colour in every picture (the overlay's palette).
Rgb8 object_color(int id);

/// A virtual camera (optical frame V in C) `distance_m` from `target_C`, looking at it: from
/// the input's origin side when `from_origin` (the sensor's own view), else from above along
/// `up_C`, tilted 35 degrees towards the origin's side so that sides read as well as tops.
Eigen::Isometry3f view_camera(const Eigen::Vector3f& target_C, const Eigen::Vector3f& up_C, bool from_origin,
                              float distance_m);

/// Renders `cloud` (each point a 3 x 3 pixel square: the table tinted blue, objects in the
/// segmentation's colours, the target's outline colour brighter, the rest in its colours or
/// grey) and `meshes` (flat-shaded by their facing) through `K` from `X_CV`. `labels` as in
/// Scene (one per point, or empty).
RgbImage render_scene_view(const Cloud& cloud, const std::vector<std::uint16_t>& labels, int target_id,
                           const std::vector<ViewMesh>& meshes, const Eigen::Isometry3f& X_CV,
                           const CameraIntrinsics& K);

/// Draws `meshes` (given in C) over `img` through `K` from `X_CV`, z-buffered among
/// themselves and flat-shaded by their facing as in render_scene_view (the overlay's hand).
void draw_meshes(RgbImage& img, const std::vector<ViewMesh>& meshes, const Eigen::Isometry3f& X_CV,
                 const CameraIntrinsics& K);

}  // namespace graspga
