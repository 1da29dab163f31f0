// The PCD loader: the project's header check, then PCL's reader on what it accepted.
#include "fuzz_support.hpp"
#include "graspga/perception/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = graspga::fuzz::write_input("input.pcd", data, size);
  graspga::fuzz::expect_clean("load_cloud(.pcd)", [&] { graspga::load_cloud(path); });
  return 0;
}
