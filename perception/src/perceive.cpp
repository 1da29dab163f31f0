#include "graspga/perception/perceive.hpp"

#include <chrono>
#include <filesystem>

namespace graspga {

namespace fs = std::filesystem;

InputSpec with_companion_files(InputSpec spec) {
  const fs::path path(spec.path);
  if (spec.path.empty() || path.extension() == ".pcd" || path.extension() == ".ply") return spec;
  const fs::path dir = path.parent_path();
  if (spec.intrinsics_path.empty() && !spec.intrinsics && fs::is_regular_file(dir / "camera_info.yaml"))
    spec.intrinsics_path = (dir / "camera_info.yaml").string();
  if (spec.rgb_path.empty() && fs::is_regular_file(dir / "rgb.png") && path.filename() != "rgb.png")
    spec.rgb_path = (dir / "rgb.png").string();
  return spec;
}

Perceived perceive(const InputSpec& input, const SegmentationParams& params, const TargetSelector& target) {
  using Clock = std::chrono::steady_clock;
  Perceived p;
  const auto t0 = Clock::now();
  p.input = load_input(input);
  const auto t1 = Clock::now();
  p.scene = segment_scene(p.input.cloud, params);
  p.target = choose_target(p.scene, p.input.cloud, target);
  p.load_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  p.segment_ms = std::chrono::duration<double, std::milli>(Clock::now() - t1).count();
  return p;
}

}  // namespace graspga
