#pragma once
// `graspga segment`: options and the run function (apps/ wires modules, writes outputs).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <array>
#include <string>

#include "graspga/core/output_folder.hpp"

#include "graspga/perception/perceive.hpp"
#include "graspga/perception/scene_view.hpp"
#include "graspga/reconstruction/object_model.hpp"

namespace graspga::app {

/// Options shared by every command that reads sensor input and segments it.
struct PerceptionOptions {
  InputSpec input;  ///< the (first) input
  /// As given on the command line: one input, or several views of one scene.
  std::vector<std::string> inputs;
  std::vector<std::string> poses;  ///< --poses: a TUM trajectory, or a pose file per view
  FusionParams fusion;
  std::string intrinsics_given;  ///< --intrinsics as given (finalize()): applies to every view
  double fx = 0, fy = 0, cx = 0, cy = 0;
  SegmentationParams seg;
  ReconstructionParams recon;
  std::vector<float> crop, up;
  std::string object = "best";
  std::vector<int> object_pixel;
  std::string completion = "mirror", mesh = "hull";
  /// `plan --frame`: the frame grasps.json and scene.ply are written in: "camera" (the first
  /// view's camera frame) or "world" (the views' world W; several views only).
  std::string frame = "camera";
  bool world_frame() const { return frame == "world"; }
  /// Views given in memory rather than as `inputs` (Python's arrays): for finalize()'s checks.
  std::size_t views_in_memory = 0;
  std::array<CLI::Option*, 4> pinhole{};  ///< --fx --fy --cx --cy, to see which were given
  /// Applies the parsed strings and vectors to the params structs. @throws Error(kUsage).
  void finalize();
  TargetSelector selector() const;
  /// Several views given (finalize() applied).
  bool multi_view() const { return inputs.size() > 1; }
  /// The views as inputs (each with its companion files), the first being `input`.
  std::vector<InputSpec> view_specs() const;
};

/// Several views (perceived.views): one entry each with its pose as given (X_WC) and as used
/// (X_FC, F = the first view's camera frame), the registration's correction and residuals.
nlohmann::json views_json(const Perceived& perceived);

/// The input perceived: one input (perceive()) or several views fused (perceive_views()).
Perceived perceive_options(const PerceptionOptions& po);

void add_perception_options(CLI::App& cmd, PerceptionOptions& o);

struct SegmentOptions {
  PerceptionOptions perception;
  std::string out;
  bool quiet = false;
  bool print_config = false;
  std::string config;
  CLI::App* command = nullptr;
};

void add_segment_command(CLI::App& app, SegmentOptions& o);
int run_segment(SegmentOptions& o);

/// segments.json (docs/formats.md) of a perceived scene; `models` one per object, or empty.
nlohmann::json segments_json(const PerceptionOptions& po, const Perceived& perceived,
                             const std::vector<ObjectModel>& models);
/// Writes segments.json (`j`, with its files added), the labels, the overlay, view.html and each
/// model's clouds and meshes into `out`.
void write_segmentation(OutputFolder& out, const Perceived& perceived, const std::vector<ObjectModel>& models,
                        nlohmann::json& j);
/// The names `segment` writes (OutputFolder patterns).
const std::vector<std::string>& segmentation_outputs();
/// The files a command reads (its `--out` never writes over them): the input, the
/// intrinsics and colour image, and `extra` (--config, --hand).
std::vector<std::string> input_files(const InputSpec& in, std::vector<std::string> extra);
/// Every view's files and the pose files too.
std::vector<std::string> input_files(const PerceptionOptions& po, std::vector<std::string> extra);
/// A picture of the scene and `meshes` from a virtual camera (scene_view.hpp): from the
/// sensor's side when the input's origin is a sensor, else from above the model.
RgbImage render_view(const Perceived& perceived, const ObjectModel& model, const std::vector<ViewMesh>& meshes);
/// The plane report on stdout (unless quiet), the warnings on stderr.
void print_perception(const Perceived& perceived, bool quiet);

}  // namespace graspga::app
