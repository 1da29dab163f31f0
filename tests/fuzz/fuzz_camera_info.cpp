// Intrinsics files: ROS camera_info YAML and OpenCV calibration YAML/XML (the loader tells
// them apart by their content).
#include "fuzz_support.hpp"
#include "graspga/perception/camera.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = graspga::fuzz::write_input("camera_info.yaml", data, size);
  graspga::fuzz::expect_clean("load_intrinsics", [&] { graspga::load_intrinsics(path); });
  return 0;
}
