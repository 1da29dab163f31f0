#pragma once
/// @file
/// The files of `segment` and `plan` (docs/formats.md), each written whole or not at all into
/// an OutputFolder: the JSON, the pictures (overlay.png or view.png, view.html), scene.ply,
/// the convergence history, each object's clouds and meshes.
#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "graspga/core/image.hpp"
#include "graspga/core/output_folder.hpp"
#include "graspga/perception/scene_view.hpp"
#include "graspga/pipeline/pipeline.hpp"

namespace graspga {

/// The names `segment` writes (OutputFolder patterns).
const std::vector<std::string>& segmentation_outputs();
/// The names `plan` writes (OutputFolder patterns).
const std::vector<std::string>& plan_outputs();

/// Writes segments.json (`j`, with its files added), the labels, the overlay, view.html and
/// each model's clouds and meshes into `out`.
void write_segmentation(OutputFolder& out, const Perceived& perceived, const std::vector<ObjectModel>& models,
                        nlohmann::json& j);

/// Writes a plan's files into `out` (grasps.json last, with its timings_ms; `t0` is the
/// plan's start, for the total) and returns grasps.json as written.
nlohmann::json write_plan_outputs(OutputFolder& out, const PlanProducts& products,
                                  std::chrono::steady_clock::time_point t0);

/// A picture of the scene and `meshes` from a virtual camera (scene_view.hpp): from the
/// sensor's side when the input's origin is a sensor, else from above the model.
RgbImage render_view(const Perceived& perceived, const ObjectModel& model, const std::vector<ViewMesh>& meshes);

}  // namespace graspga
