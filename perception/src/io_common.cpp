#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "graspga/core/error.hpp"
#include "graspga/core/mesh.hpp"
#include "graspga/perception/io.hpp"

namespace graspga {

void check_readable_file(const std::string& path, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw Error(ErrorKind::kBadInput, path + ": " + what + " not found");
  if (S_ISDIR(st.st_mode))
    throw Error(ErrorKind::kBadInput, path + ": expected a " + what + " file, found a directory");
  if (!S_ISREG(st.st_mode)) throw Error(ErrorKind::kBadInput, path + ": expected a regular " + what + " file");
  if (::access(path.c_str(), R_OK) != 0)
    throw Error(ErrorKind::kBadInput, path + ": " + what + " is not readable (permissions)");
  if (st.st_size == 0) throw Error(ErrorKind::kBadInput, path + ": " + what + " is empty (0 bytes)");
}

InputKind input_kind(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".pcd") return InputKind::kPcd;
  if (ext == ".ply") return ply_has_faces(path) ? InputKind::kMesh : InputKind::kPly;
  if (ext == ".obj" || ext == ".stl") return InputKind::kMesh;
  if (ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".exr") return InputKind::kDepthImage;
  throw Error(ErrorKind::kBadInput,
              path + ": unknown input type '" + ext +
                  "' (expected a .pcd or .ply cloud, a .obj/.stl/.ply mesh, or a .png/.tif/.tiff/.exr depth image)");
}

}  // namespace graspga
