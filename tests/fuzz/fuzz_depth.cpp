// Depth images through the decoders (libpng, libtiff, OpenEXR): the first byte picks PNG, TIFF or EXR; the depth
// image and the colour image readers both see the file.
#include "fuzz_support.hpp"
#include "graspga/perception/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* names[] = {"input.png", "input.tif", "input.exr"};
  const std::string path = graspga::fuzz::write_input(names[data[0] % 3], data + 1, size - 1);
  graspga::fuzz::expect_clean("load_depth_image", [&] { graspga::load_depth_image(path, 1000.0); });
  graspga::fuzz::expect_clean("load_rgb_image", [&] { graspga::load_rgb_image(path); });
  return 0;
}
