#pragma once
/// @file
/// view.html: one self-contained, interactive 3-D page of a scene (the cloud, the table, the
/// object models, and a list of items such as grasps or objects, each drawn while selected).
/// The renderer is three.js r111 from Debian's libjs-three, inlined at build time with its
/// OrbitControls; the page opens from disk, offline, with no server. All geometry is given
/// in one frame C (the input's), metres. Format and controls: docs/formats.md.
#include <Eigen/Geometry>
#include <string>
#include <utility>
#include <vector>

#include "graspga/core/cloud.hpp"
#include "graspga/core/mesh.hpp"
#include "graspga/perception/camera.hpp"

namespace graspga {

/// Label / value rows of a table in the page's panel.
using PageFacts = std::vector<std::pair<std::string, std::string>>;

/// Triangles in C, in one colour or in their `vertex_colors` when those are given, shaded.
struct PageMesh {
  std::string layer;  ///< the panel's toggle that shows it
  TriangleMesh mesh_C;
  Rgb8 color{200, 200, 200};
  float opacity = 1.f;
  bool flat = false;  ///< flat shading (boxes, links); else smooth
};

/// Line segments in C: `segments_C[2k]` to `segments_C[2k + 1]`.
struct PageLines {
  std::string layer;
  std::vector<Eigen::Vector3f> segments_C;
  Rgb8 color{40, 40, 40};
};

/// Points in C with one colour each; `size_m` is the drawn size of a point.
struct PagePoints {
  std::string layer;
  std::vector<Eigen::Vector3f> points_C;
  std::vector<Rgb8> colors;
  float size_m = 0.003f;
};

/// An entry of the page's list (a grasp, an object): its numbers, and what is drawn only
/// while it is the selected one.
struct PageItem {
  std::string label;
  PageFacts facts;
  std::vector<PageMesh> meshes;
  std::vector<PageLines> lines;
};

/// The page's first view, which "camera view" returns to: a pinhole `K` at `X_CV` (the
/// input's own camera: identity, `real_camera`, and its frustum is drawn; else a virtual
/// camera placed to see the object). Orbiting turns about the point on the view's axis at
/// the depth of `orbit_target_C`, so that the first view is exactly K's projection.
struct PageView {
  CameraIntrinsics K;
  Eigen::Isometry3f X_CV = Eigen::Isometry3f::Identity();
  bool real_camera = false;
  Eigen::Vector3f orbit_target_C{0, 0, 1};
};

struct ScenePage {
  std::string title;
  PageFacts facts;  ///< the scene's numbers, at the head of the panel
  std::vector<PagePoints> clouds;
  std::vector<PageMesh> meshes;
  std::vector<PageLines> lines;
  std::string items_heading = "items";
  std::vector<PageItem> items;
  int selected_item = 0;                   ///< the item shown first
  std::vector<std::string> hidden_layers;  ///< toggles that start off
  std::vector<std::string> notes;          ///< shown under the title (warnings, doubts)
  PageView view;
};

/// Lines of the twelve edges of the axis-aligned box [lo, hi] (C).
PageLines box_lines(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const std::string& layer, const Rgb8& color);

/// The page as one HTML document: three.js, the page's script and the data inline.
std::string render_scene_page(const ScenePage& page);

}  // namespace graspga
