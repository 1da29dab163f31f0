#pragma once
/// @file
/// Perception as one call: an input (a cloud, or a depth image with its intrinsics) loaded,
/// the table found, the objects segmented and the target chosen. What `segment`, `plan` and
/// the Python module all start with.
#include "graspga/perception/input.hpp"
#include "graspga/perception/segmentation.hpp"

namespace graspga {

/// The files a depth image comes with, where the user named none: `camera_info.yaml` beside
/// the image (the layout of the bundled samples and of graspga-make-scenes) unless
/// intrinsics were given, and `rgb.png` beside it. Clouds (.pcd, .ply) are returned as they
/// are. Only files that exist are filled in.
InputSpec with_companion_files(InputSpec spec);

struct Perceived {
  LoadedInput input;
  Scene scene;
  int target = 0;  ///< the chosen object's id in scene.objects
  double load_ms = 0, segment_ms = 0;
};

/// Loads `input`, segments it and chooses the target.
/// @throws Error(kBadInput, kEmptyCloud, kNoPlane, kNoObject, kUsage for a bad selector).
Perceived perceive(const InputSpec& input, const SegmentationParams& params, const TargetSelector& target);

}  // namespace graspga
