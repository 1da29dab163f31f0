// PLY: the same file read as a cloud and, when its header has faces, as a mesh.
#include "fuzz_support.hpp"
#include "graspga/core/mesh.hpp"
#include "graspga/perception/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = graspga::fuzz::write_input("input.ply", data, size);
  graspga::fuzz::expect_clean("load_cloud(.ply)", [&] { graspga::load_cloud(path); });
  graspga::fuzz::expect_clean("load_mesh(.ply)", [&] { graspga::load_mesh(path); });
  return 0;
}
