#pragma once
// view.html of a segmentation and of a plan: what goes on the page (the page itself is
// rendered by perception/scene_page). Frame: the input's C, metres.
#include <string>

#include "graspga/perception/perceive.hpp"
#include "graspga/perception/scene_page.hpp"
#include "graspga/reconstruction/object_model.hpp"

namespace graspga {

/// The most input points a page draws (every k-th, for display only; docs/formats.md).
constexpr std::size_t kPagePoints = 80000;

/// The virtual camera of view.png, and of a page where the input has no camera of its own:
/// from the sensor's side, or from above when the input's origin is not a sensor.
PageView virtual_view(const Perceived& perceived, const ObjectModel& model);
/// A page's first view: the input's own camera (an organized input with intrinsics: its
/// frustum is drawn) or the virtual one.
PageView page_view(const Perceived& perceived, const ObjectModel& model);
/// What every page shows: the scene's points (in the segmentation's colours when
/// `by_label`, else their own), the table, the camera frustum.
ScenePage scene_page(const Perceived& perceived, const ObjectModel& focus, bool by_label);
/// An object model's mesh, observed surface in `observed` and inferred surface (the
/// completion's guess: mesh_by_origin_C) in `inferred`.
PageMesh model_page_mesh(const ObjectModel& model, const std::string& layer, const Rgb8& observed,
                         const Rgb8& inferred);
/// `segment`'s page: the above, every object's model, and the list of objects with their boxes.
ScenePage segmentation_page(const std::string& input_path, const Perceived& perceived,
                            const std::vector<ObjectModel>& models);

/// "12.3" with `digits` decimals.
std::string fixed(double v, int digits);

}  // namespace graspga
