// OBJ and STL meshes (ASCII and binary STL): the first byte picks the format.
#include "fuzz_support.hpp"
#include "graspga/core/mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string path = graspga::fuzz::write_input(data[0] % 2 ? "input.stl" : "input.obj", data + 1, size - 1);
  graspga::fuzz::expect_clean("load_mesh", [&] { graspga::load_mesh(path); });
  return 0;
}
