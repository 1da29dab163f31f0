// A hand: the sidecar YAML and its URDF in one input, split at a line "%%URDF%%" (the seeds
// are the bundled hands, with `urdf: hand.urdf`). Without the marker the input is the sidecar
// and the URDF is empty. Mesh collision files are not fuzzed here (fuzz_mesh covers them).
#include <cstring>

#include "fuzz_support.hpp"
#include "graspga/planner/hand/hand_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char marker[] = "\n%%URDF%%\n";
  const std::string all(reinterpret_cast<const char*>(data), size);
  const std::size_t at = all.find(marker);
  const std::string sidecar = all.substr(0, at);
  const std::string urdf = at == std::string::npos ? std::string() : all.substr(at + std::strlen(marker));
  graspga::fuzz::write_input("hand.urdf", reinterpret_cast<const std::uint8_t*>(urdf.data()), urdf.size());
  const std::string path =
      graspga::fuzz::write_input("hand.yaml", reinterpret_cast<const std::uint8_t*>(sidecar.data()), sidecar.size());
  graspga::fuzz::expect_clean("load_hand", [&] { graspga::load_hand(path); });
  return 0;
}
