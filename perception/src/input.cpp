#include "graspga/perception/input.hpp"

#include <cmath>

#include "graspga/core/error.hpp"

namespace graspga {

LoadedInput load_input(const InputSpec& spec) {
  LoadedInput in;
  in.kind = input_kind(spec.path);
  if (in.kind == InputKind::kMesh) {
    in.mesh = load_mesh(spec.path);
    in.cloud.points = in.mesh.vertices;
    in.cloud.width = static_cast<int>(in.cloud.points.size());
  } else if (in.kind == InputKind::kDepthImage) {
    DepthImage depth = load_depth_image(spec.path, spec.depth_units_per_m);
    CameraIntrinsics K;
    if (spec.intrinsics) {
      K = *spec.intrinsics;
      if (K.width == 0) {
        K.width = depth.width;
        K.height = depth.height;
      }
    } else if (!spec.intrinsics_path.empty()) {
      K = load_intrinsics(spec.intrinsics_path);
    } else {
      throw Error(ErrorKind::kBadInput, spec.path +
                                            ": a depth image needs camera intrinsics: give --intrinsics "
                                            "camera_info.yaml or --fx --fy --cx --cy");
    }
    // Sizes compared here, where the files are known, so that the message names them.
    const std::string k_source = spec.intrinsics ? std::string("--fx --fy --cx --cy") : spec.intrinsics_path;
    if (K.width > 0 && K.height > 0 && (K.width != depth.width || K.height != depth.height))
      throw Error(ErrorKind::kBadInput, k_source + ": the intrinsics are for " + std::to_string(K.width) + "x" +
                                            std::to_string(K.height) + " images, but " + spec.path + " is " +
                                            std::to_string(depth.width) + "x" + std::to_string(depth.height));
    if (!spec.rgb_path.empty()) {
      in.rgb = load_rgb_image(spec.rgb_path);
      if (in.rgb.width != depth.width || in.rgb.height != depth.height)
        throw Error(ErrorKind::kBadInput, spec.rgb_path + ": colour image is " + std::to_string(in.rgb.width) + "x" +
                                              std::to_string(in.rgb.height) + " but the depth image " + spec.path +
                                              " is " + std::to_string(depth.width) + "x" +
                                              std::to_string(depth.height));
    }
    in.cloud = depth_to_cloud(depth, K, in.rgb.empty() ? nullptr : &in.rgb);
    in.intrinsics = K;
  } else {
    in.cloud = load_cloud(spec.path);
    if (in.cloud.empty()) throw Error(ErrorKind::kEmptyCloud, spec.path + ": the cloud has no points");
    if (in.cloud.organized()) {
      in.intrinsics = spec.intrinsics ? spec.intrinsics : estimate_intrinsics(in.cloud);
      if (!spec.rgb_path.empty()) {
        in.rgb = load_rgb_image(spec.rgb_path);
        if (in.rgb.width != in.cloud.width || in.rgb.height != in.cloud.height)
          throw Error(ErrorKind::kBadInput, spec.rgb_path + ": colour image is " + std::to_string(in.rgb.width) + "x" +
                                                std::to_string(in.rgb.height) + " but the organized cloud is " +
                                                std::to_string(in.cloud.width) + "x" + std::to_string(in.cloud.height));
      } else if (in.cloud.has_colors()) {
        in.rgb.width = in.cloud.width;
        in.rgb.height = in.cloud.height;
        in.rgb.pixels = in.cloud.colors;
      }
    }
  }
  return in;
}

LoadedInput make_depth_input(DepthImage depth, const CameraIntrinsics& intrinsics, RgbImage rgb) {
  const std::size_t n = static_cast<std::size_t>(depth.width) * static_cast<std::size_t>(depth.height);
  if (depth.width <= 0 || depth.height <= 0 || depth.depth_m.size() != n)
    throw Error(ErrorKind::kBadInput, "depth array: expected a non-empty H x W image, got " +
                                          std::to_string(depth.height) + " x " + std::to_string(depth.width) +
                                          " with " + std::to_string(depth.depth_m.size()) + " values");
  CameraIntrinsics K = intrinsics;
  check_intrinsics(K, "K");
  if (K.width == 0) {
    K.width = depth.width;
    K.height = depth.height;
  }
  if (K.width != depth.width || K.height != depth.height)
    throw Error(ErrorKind::kBadInput, "K: the intrinsics are for " + std::to_string(K.width) + "x" +
                                          std::to_string(K.height) + " images, but the depth array is " +
                                          std::to_string(depth.width) + "x" + std::to_string(depth.height));
  for (float& z : depth.depth_m)
    if (!std::isfinite(z) || z < 0) z = 0.f;
  if (!rgb.empty() && (rgb.width != depth.width || rgb.height != depth.height))
    throw Error(ErrorKind::kBadInput, "rgb array: colour image is " + std::to_string(rgb.width) + "x" +
                                          std::to_string(rgb.height) + " but the depth array is " +
                                          std::to_string(depth.width) + "x" + std::to_string(depth.height));
  LoadedInput in;
  in.kind = InputKind::kDepthImage;
  in.rgb = std::move(rgb);
  in.cloud = depth_to_cloud(depth, K, in.rgb.empty() ? nullptr : &in.rgb);
  in.intrinsics = K;
  return in;
}

LoadedInput make_cloud_input(Cloud cloud, RgbImage rgb) {
  if (cloud.width < 0 || cloud.height < 1 ||
      static_cast<std::size_t>(cloud.width) * static_cast<std::size_t>(cloud.height) != cloud.points.size())
    throw Error(ErrorKind::kBadInput, "points array: width x height (" + std::to_string(cloud.width) + " x " +
                                          std::to_string(cloud.height) + ") is not the number of points (" +
                                          std::to_string(cloud.points.size()) + ")");
  if (cloud.empty()) throw Error(ErrorKind::kEmptyCloud, "points array: the cloud has no points");
  LoadedInput in;
  in.kind = InputKind::kPcd;
  if (!rgb.empty()) {
    if (rgb.width != cloud.width || rgb.height != cloud.height)
      throw Error(ErrorKind::kBadInput, "rgb array: colour image is " + std::to_string(rgb.width) + "x" +
                                            std::to_string(rgb.height) + " but the cloud is " +
                                            std::to_string(cloud.width) + "x" + std::to_string(cloud.height));
    cloud.colors = rgb.pixels;
  }
  in.cloud = std::move(cloud);
  if (in.cloud.organized()) {
    in.intrinsics = estimate_intrinsics(in.cloud);
    if (in.cloud.has_colors()) {
      in.rgb.width = in.cloud.width;
      in.rgb.height = in.cloud.height;
      in.rgb.pixels = in.cloud.colors;
    }
  }
  return in;
}

}  // namespace graspga
