// The bad-input corpus: over a hundred malformed inputs and options across every input kind,
// each run through the graspga program as a user would, under a time limit (a hang fails)
// and, outside the sanitizer build, a memory limit (unbounded allocation fails). Each case
// asserts its documented exit code (docs/cli.md) and a piece of the message that names the
// problem; where a file is at fault, the message names the file too. A crash fails (the
// shell reports a signal, not one of the codes).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace graspga {
namespace {

namespace fs = std::filesystem;

struct BadCase {
  std::string name;
  std::vector<std::pair<std::string, std::string>> files;  // written into the case's folder; "@path" copies
  std::string args;                                        // {d}: the case's folder, {s}: the glass sample
  int code;
  std::string message;   // a piece of the message that names the problem
  std::string env = {};  // environment assignments before the program, if any
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

std::string S(const char* bytes, std::size_t n) { return std::string(bytes, n); }

std::string pcd(const std::string& fields, const std::string& size, const std::string& type, const std::string& count,
                const std::string& width, const std::string& height, const std::string& points, const std::string& data,
                const std::string& body = "") {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " + size + "\nTYPE " + type + "\nCOUNT " + count +
         "\nWIDTH " + width + "\nHEIGHT " + height + "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + points + "\nDATA " + data +
         "\n" + body;
}
std::string xyz_pcd(const std::string& points, const std::string& data, const std::string& body) {
  return pcd("x y z", "4 4 4", "F F F", "1 1 1", points, "1", points, data, body);
}

std::string ply_head(const std::string& format, const std::string& elements) {
  return "ply\nformat " + format + " 1.0\n" + elements + "end_header\n";
}
const std::string kVertex = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
const std::string kTri = "0 0 0\n1 0 0\n0 1 0\n";

std::string stl_binary(std::uint32_t declared, std::size_t actual) {
  std::string s(80, ' ');
  s.append(reinterpret_cast<const char*>(&declared), 4);
  s.append(actual * 50, '\0');
  return s;
}

std::string png_header(std::uint32_t w, std::uint32_t h, int depth, int colour) {
  // Signature and an IHDR chunk (CRC not checked by every decoder: zero), then nothing.
  std::string s = "\x89PNG\r\n\x1a\n";
  auto be32 = [&](std::uint32_t v) {
    for (int k = 3; k >= 0; --k) s.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
  };
  be32(13);
  s += "IHDR";
  be32(w);
  be32(h);
  s.push_back(static_cast<char>(depth));
  s.push_back(static_cast<char>(colour));
  s.append(3, '\0');
  be32(0);
  return s;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

const std::string& hands_dir() {
  static const std::string d = std::string(GRASPGA_SOURCE_DIR) + "/data/hands";
  return d;
}
/// The parallel gripper's sidecar and URDF with one replacement made in one of them.
std::vector<std::pair<std::string, std::string>> hand(const std::string& in_file, const std::string& from,
                                                      const std::string& to, const std::string& from2 = "",
                                                      const std::string& to2 = "") {
  std::string yaml = read_text(hands_dir() + "/parallel.yaml");
  std::string urdf = read_text(hands_dir() + "/parallel.urdf");
  std::string& target = in_file == "urdf" ? urdf : yaml;
  for (const auto& [a, b] : {std::pair{from, to}, std::pair{from2, to2}}) {
    if (a.empty()) continue;
    const std::size_t at = target.find(a);
    if (at == std::string::npos) throw std::runtime_error("test setup: '" + a + "' not in the hand");
    target.replace(at, a.size(), b);
  }
  return {{"h.yaml", yaml}, {"parallel.urdf", urdf}};
}
/// The URDF with the two fingers each other's parent: a joint cycle cut off from the base.
std::vector<std::pair<std::string, std::string>> cyclic_hand() {
  return hand("urdf", "<joint name=\"left_finger_joint\" type=\"prismatic\">\n    <parent link=\"hand\"/>",
              "<joint name=\"left_finger_joint\" type=\"prismatic\">\n    <parent link=\"right_finger\"/>",
              "<joint name=\"right_finger_joint\" type=\"prismatic\">\n    <parent link=\"hand\"/>",
              "<joint name=\"right_finger_joint\" type=\"prismatic\">\n    <parent link=\"left_finger\"/>");
}

const std::string kPlan = "plan {s}/depth.png --out {d}/o --evaluations 2000 --threads 1 -q ";
const std::string kSeg = "segment {d}/x.pcd --out {d}/o ";
/// Two views of the glass sample (the same image twice), for the pose files of each case.
const std::string kMv = "segment {s}/depth.png {s}/depth.png --out {d}/o ";
const std::string kNoViewpointPcd =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS "
    "3\nDATA ascii\n0 0 1\n0 0.1 1\n0.1 0 1\n";

std::vector<BadCase> cases() {
  const std::string src = GRASPGA_SOURCE_DIR;
  std::vector<BadCase> c = {
      // ---- PCD (exit 3 naming the file; 4 for no valid point)
      {"pcd_issue_header", {{"x.pcd", " .Pg\nS7\nFIELDSS rDATA biYnF r"}}, kSeg, 3, "header line 1"},
      {"pcd_empty_file", {{"x.pcd", ""}}, kSeg, 3, "empty (0 bytes)"},
      {"pcd_no_data_line", {{"x.pcd", "VERSION 0.7\nFIELDS x y z\n"}}, kSeg, 3, "no DATA line"},
      {"pcd_huge_count",
       {{"x.pcd", pcd("x y z", "4 4 4", "F F F", "1 1 100000000", "10", "1", "10", "binary", std::string(1300, 'a'))}},
       kSeg,
       3,
       "COUNT of field 'z'"},
      {"pcd_compressed_zero_sizes",
       {{"x.pcd", xyz_pcd("5", "binary_compressed", std::string(8, '\0'))}},
       kSeg,
       3,
       "compressed data of 0 bytes"},
      {"pcd_points_mismatch",
       {{"x.pcd", pcd("x y z", "4 4 4", "F F F", "1 1 1", "4", "3", "10", "ascii")}},
       kSeg,
       3,
       "is not POINTS"},
      {"pcd_bad_size",
       {{"x.pcd", pcd("x y z", "4 3 4", "F F F", "1 1 1", "1", "1", "1", "ascii", "0 0 1\n")}},
       kSeg,
       3,
       "SIZE of field 'y'"},
      {"pcd_bad_type",
       {{"x.pcd", pcd("x y z", "4 4 4", "F X F", "1 1 1", "1", "1", "1", "ascii", "0 0 1\n")}},
       kSeg,
       3,
       "TYPE of field 'y'"},
      {"pcd_half_float",
       {{"x.pcd", pcd("x y z", "2 4 4", "F F F", "1 1 1", "1", "1", "1", "ascii", "0 0 1\n")}},
       kSeg,
       3,
       "float of 2 bytes"},
      {"pcd_size_count",
       {{"x.pcd", pcd("x y z", "4 4", "F F F", "1 1 1", "1", "1", "1", "ascii", "0 0 1\n")}},
       kSeg,
       3,
       "SIZE has 2 entries"},
      {"pcd_binary_truncated", {{"x.pcd", xyz_pcd("100", "binary", std::string(120, '\0'))}}, kSeg, 3, "truncated"},
      {"pcd_ascii_truncated",
       {{"x.pcd", xyz_pcd("30", "ascii", std::string(60, ' ') + "0 0 1\n0 0 1\n")}},
       kSeg,
       3,
       "truncated"},
      {"pcd_ascii_not_a_number",
       {{"x.pcd", xyz_pcd("2", "ascii", "0 0 1\n0 zero 1\n")}},
       kSeg,
       3,
       "field 'y' expects a number"},
      {"pcd_ascii_int_out_of_range",
       {{"x.pcd", pcd("x y z label", "4 4 4 1", "F F F U", "1 1 1 1", "1", "1", "1", "ascii", "0 0 1 300\n")}},
       kSeg,
       3,
       "field 'label' expects an unsigned integer of 1 bytes"},
      {"pcd_compressed_garbage",
       {{"x.pcd", xyz_pcd("2", "binary_compressed", S("\x10\0\0\0\x18\0\0\0", 8) + std::string(16, '\xff'))}},
       kSeg,
       3,
       "compressed data is malformed"},
      {"pcd_compressed_ratio",
       {{"x.pcd", xyz_pcd("1000000", "binary_compressed", S("\x04\0\0\0\x00\x1b\xb7\0", 8) + "abcd")}},
       kSeg,
       3,
       "cannot unpack"},
      {"pcd_no_xyz",
       {{"x.pcd", pcd("a b c", "4 4 4", "F F F", "1 1 1", "1", "1", "1", "ascii", "0 0 1\n")}},
       kSeg,
       3,
       "expected fields x, y, z"},
      {"pcd_bad_data_kind", {{"x.pcd", xyz_pcd("1", "zipped", "0 0 1\n")}}, kSeg, 3, "DATA expects"},
      {"pcd_viewpoint_nan",
       {{"x.pcd",
         "VERSION 0.7\nFIELDS x\nSIZE 4\nTYPE F\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 nan 1 0 0 0\nPOINTS "
         "1\nDATA ascii\n0\n"}},
       kSeg,
       3,
       "VIEWPOINT value 'nan'"},
      {"pcd_negative_width",
       {{"x.pcd", pcd("x y z", "4 4 4", "F F F", "1 1 1", "-5", "1", "5", "ascii")}},
       kSeg,
       3,
       "WIDTH expects one whole number"},
      {"pcd_billions_of_points", {{"x.pcd", xyz_pcd("4000000000", "ascii", "0 0 1\n")}}, kSeg, 3, "POINTS"},
      {"pcd_unknown_line", {{"x.pcd", "VERSION 0.7\nCOLOUR blue\n"}}, kSeg, 3, "unknown header line 'COLOUR blue'"},
      {"pcd_second_fields", {{"x.pcd", "VERSION 0.7\nFIELDS x y z\nFIELDS x y z\n"}}, kSeg, 3, "a second FIELDS"},
      {"pcd_size_first", {{"x.pcd", "VERSION 0.7\nSIZE 4 4 4\nFIELDS x y z\n"}}, kSeg, 3, "SIZE before FIELDS"},
      {"pcd_missing_file", {}, kSeg, 3, "x.pcd: point cloud not found"},
      {"pcd_is_a_directory", {{"x.pcd/keep", "x"}}, kSeg, 3, "found a directory"},
      {"pcd_all_nan", {{"x.pcd", xyz_pcd("3", "ascii", "nan nan nan\nnan nan nan\nnan nan nan\n")}}, kSeg, 4, "finite"},
      {"pcd_fuzz_cr_lines",
       {{"x.pcd", "@" + src + "/tests/fuzz/regressions/pcd/crash-4d0243bd59c0"}},
       kSeg,
       6,
       "hull"},  // crashed PCL's reader; read now, its 12 points are too few for an object
      // ---- PLY clouds and meshes
      {"ply_empty", {{"x.ply", ""}}, "segment {d}/x.ply --out {d}/o", 3, "empty (0 bytes)"},
      {"ply_magic_only", {{"x.ply", "ply\n"}}, "segment {d}/x.ply --out {d}/o", 3, "end_header"},
      {"ply_bad_format",
       {{"x.ply", ply_head("binary_middle_endian", kVertex) + kTri}},
       "segment {d}/x.ply --out {d}/o",
       3,
       "format"},
      {"ply_count_beyond_file",
       {{"x.ply", ply_head("binary_little_endian",
                           "element vertex 1000000\nproperty float x\nproperty float y\nproperty float z\n") +
                      std::string(40, '\0')}},
       "segment {d}/x.ply --out {d}/o",
       3,
       "x.ply"},
      {"ply_no_xyz",
       {{"x.ply", ply_head("ascii", "element vertex 1\nproperty float a\n") + "1\n"}},
       "segment {d}/x.ply --out {d}/o",
       3,
       "without x, y and z"},
      {"ply_long_list",
       {{"x.ply", ply_head("ascii", kVertex + "element face 1\nproperty list uchar int vertex_indices\n") + kTri +
                      "255 " + std::string(100, '0') + "\n"}},
       "segment {d}/x.ply --out {d}/o",
       3,
       "x.ply"},
      {"ply_face_out_of_range",
       {{"x.ply",
         ply_head("ascii", kVertex + "element face 1\nproperty list uchar int vertex_indices\n") + kTri + "3 0 1 7\n"}},
       "segment {d}/x.ply --out {d}/o",
       3,
       "out of range"},
      {"ply_unknown_type",
       {{"x.ply", ply_head("ascii", "element vertex 1\nproperty flt x\n") + "1\n"}},
       "segment {d}/x.ply --out {d}/o",
       3,
       "x.ply"},
      {"ply_binary_truncated",
       {{"x.ply", ply_head("binary_little_endian", kVertex) + std::string(20, '\0')}},
       "segment {d}/x.ply --out {d}/o",
       3,
       "x.ply"},
      {"ply_ascii_not_a_number",
       {{"x.ply", ply_head("ascii", kVertex) + "0 0 0\n1 one 0\n0 1 0\n"}},
       "segment {d}/x.ply --out {d}/o",
       3,
       "x.ply"},
      {"ply_fuzz_huge_index",
       {{"x.ply", "@" + src + "/tests/fuzz/regressions/ply/crash-04c1652e7da7"}},
       "segment {d}/x.ply --out {d}/o",
       3,
       "is not an index"},
      {"ply_float_colour",
       {{"x.ply", ply_head("ascii", kVertex.substr(0, kVertex.size()) + "property float red\n") + "0 0 0 1\n"}},
       "segment {d}/x.ply --out {d}/o",
       3,
       "x.ply"},
      // ---- OBJ and STL meshes
      {"obj_empty", {{"m.obj", "# nothing\n"}}, "segment {d}/m.obj --out {d}/o", 3, "m.obj"},
      {"obj_index_zero",
       {{"m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"}},
       "segment {d}/m.obj --out {d}/o",
       3,
       "m.obj"},
      {"obj_index_beyond",
       {{"m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"}},
       "segment {d}/m.obj --out {d}/o",
       3,
       "m.obj"},
      {"obj_nan_vertex",
       {{"m.obj", "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}},
       "segment {d}/m.obj --out {d}/o",
       3,
       "m.obj"},
      {"obj_two_coordinates",
       {{"m.obj", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}},
       "segment {d}/m.obj --out {d}/o",
       3,
       "m.obj"},
      {"obj_no_faces", {{"m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"}}, "segment {d}/m.obj --out {d}/o", 3, "m.obj"},
      {"stl_binary_size_mismatch", {{"m.stl", stl_binary(10, 3)}}, "segment {d}/m.stl --out {d}/o", 3, "m.stl"},
      {"stl_binary_billion_triangles",
       {{"m.stl", stl_binary(1000000000u, 1)}},
       "segment {d}/m.stl --out {d}/o",
       3,
       "m.stl"},
      {"stl_ascii_nan",
       {{"m.stl",
         "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 nan\nvertex 0 1 0\nendloop\n"
         "endfacet\nendsolid s\n"}},
       "segment {d}/m.stl --out {d}/o",
       3,
       "m.stl"},
      {"stl_ascii_truncated",
       {{"m.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"}},
       "segment {d}/m.stl --out {d}/o",
       3,
       "m.stl"},
      // ---- depth and colour images
      {"depth_garbage_png",
       {{"d.png", "this is not a png file at all"}},
       "segment {d}/d.png --out {d}/o",
       3,
       "cannot decode depth image"},
      {"depth_empty_png", {{"d.png", ""}}, "segment {d}/d.png --out {d}/o", 3, "empty (0 bytes)"},
      {"depth_truncated_png",
       {{"d.png", png_header(64, 48, 16, 0)}},
       "segment {d}/d.png --out {d}/o",
       3,
       "cannot decode depth image"},
      {"depth_huge_png_header",
       {{"d.png", png_header(100000, 100000, 16, 0)}},
       "segment {d}/d.png --out {d}/o",
       3,
       "d.png"},
      {"depth_large_png_header",
       {{"d.png", png_header(30000, 30000, 16, 0)}},
       "segment {d}/d.png --out {d}/o",
       3,
       "d.png"},
      {"depth_8bit",
       {{"d.png", "@@" + src + "/tests/fuzz/corpus/depth/grey8.png"}},
       "segment {d}/d.png --out {d}/o",
       3,
       "8-bit images cannot hold depth"},
      {"depth_colour_as_depth",
       {{"d.png", "@" + src + "/data/samples/glass/rgb.png"}},
       "segment {d}/d.png --out {d}/o --fx 525 --fy 525 --cx 319.5 --cy 239.5",
       3,
       "single-channel"},
      {"depth_garbage_tiff", {{"d.tif", "II*\0garbage garbage"}}, "segment {d}/d.tif --out {d}/o", 3, "d.tif"},
      {"depth_garbage_exr", {{"d.exr", "v/1\x01 not an exr"}}, "segment {d}/d.exr --out {d}/o", 3, "d.exr"},
      {"depth_unknown_extension", {{"d.bmpx", "BM"}}, "segment {d}/d.bmpx --out {d}/o", 3, "d.bmpx"},
      {"depth_all_zero",
       {{"d.png", "@@" + src + "/tests/fuzz/corpus/depth/depth16.png"}},
       "segment {d}/d.png --out {d}/o --fx 5 --fy 5 --cx 3.5 --cy 2.5 --max-range 0.1",
       4,
       "finite"},
      {"depth_intrinsics_size_mismatch",
       {{"ci.yaml", "image_width: 320\nimage_height: 240\nK: [262, 0, 160, 0, 262, 120, 0, 0, 1]\n"}},
       "segment {s}/depth.png --intrinsics {d}/ci.yaml --out {d}/o",
       3,
       "ci.yaml: the intrinsics are for 320x240"},
      {"rgb_wrong_size",
       {{"c.png", "@@" + src + "/tests/fuzz/corpus/depth/rgb8.png"}},
       "segment {s}/depth.png --rgb {d}/c.png --out {d}/o",
       3,
       "c.png"},
      {"rgb_garbage",
       {{"c.png", "not a picture"}},
       "segment {s}/depth.png --rgb {d}/c.png --out {d}/o",
       3,
       "cannot decode colour image"},
      // ---- intrinsics files
      {"ci_empty",
       {{"ci.yaml", ""}},
       "segment {s}/depth.png --intrinsics {d}/ci.yaml --out {d}/o",
       3,
       "empty (0 bytes)"},
      {"ci_negative_focal",
       {{"ci.yaml", "image_width: 640\nimage_height: 480\nK: [-525, 0, 320, 0, 525, 240, 0, 0, 1]\n"}},
       "segment {s}/depth.png --intrinsics {d}/ci.yaml --out {d}/o",
       3,
       "non-positive focal lengths"},
      {"ci_nan_focal",
       {{"ci.yaml", "image_width: 640\nimage_height: 480\nK: [.nan, 0, 320, 0, 525, 240, 0, 0, 1]\n"}},
       "segment {s}/depth.png --intrinsics {d}/ci.yaml --out {d}/o",
       3,
       "not finite"},
      {"ci_eight_values",
       {{"ci.yaml", "image_width: 640\nimage_height: 480\nK: [525, 0, 320, 0, 525, 240, 0, 0]\n"}},
       "segment {s}/depth.png --intrinsics {d}/ci.yaml --out {d}/o",
       3,
       "9 entries, found 8"},
      {"ci_negative_size",
       {{"ci.yaml", "image_width: -640\nimage_height: 480\nK: [525, 0, 320, 0, 525, 240, 0, 0, 1]\n"}},
       "segment {s}/depth.png --intrinsics {d}/ci.yaml --out {d}/o",
       3,
       "image size"},
      {"ci_absurd_size",
       {{"ci.yaml", "image_width: 1000000000\nimage_height: 480\nK: [525, 0, 320, 0, 525, 240, 0, 0, 1]\n"}},
       "segment {s}/depth.png --intrinsics {d}/ci.yaml --out {d}/o",
       3,
       "image size"},
      {"ci_absurd_focal",
       {{"ci.yaml", "image_width: 640\nimage_height: 480\nK: [1e30, 0, 320, 0, 1e30, 240, 0, 0, 1]\n"}},
       "segment {s}/depth.png --intrinsics {d}/ci.yaml --out {d}/o",
       3,
       "camera matrix out of range"},
      {"ci_opencv_short",
       {{"ci.yml",
         "%YAML:1.0\n---\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1., 2. ]\n"}},
       "segment {s}/depth.png --intrinsics {d}/ci.yml --out {d}/o",
       3,
       "9 data values"},
      {"ci_opencv_rows",
       {{"ci.yml",
         "%YAML:1.0\n---\ncamera_matrix: !!opencv-matrix\n   rows: 2\n   cols: 3\n   dt: d\n   data: [ 1., 0., "
         "2., 0., 1., 2. ]\n"}},
       "segment {s}/depth.png --intrinsics {d}/ci.yml --out {d}/o",
       3,
       "rows: 3"},
      {"ci_malformed_yaml",
       {{"ci.yaml", "K: [525, 0, 320\nimage_width: {\n"}},
       "segment {s}/depth.png --intrinsics {d}/ci.yaml --out {d}/o",
       3,
       "ci.yaml"},
      {"ci_binary",
       {{"ci.yaml", S("<?xml ve\0\0\0\0", 12)}},
       "segment {s}/depth.png --intrinsics {d}/ci.yaml --out {d}/o",
       3,
       "control character"},
      {"ci_xml_no_matrix",
       {{"ci.xml", "<?xml version=\"1.0\"?>\n<opencv_storage>\n<a>1</a>\n</opencv_storage>\n"}},
       "segment {s}/depth.png --intrinsics {d}/ci.xml --out {d}/o",
       3,
       "camera_matrix"},
      {"ci_directory",
       {{"ci.yaml/keep", "x"}},
       "segment {s}/depth.png --intrinsics {d}/ci.yaml --out {d}/o",
       3,
       "found a directory"},
      {"ci_fuzz_opencv_alloc",
       {{"ci.yaml", "@" + src + "/tests/fuzz/regressions/camera_info/crash-3acce9c55cd9"}},
       "segment {s}/depth.png --intrinsics {d}/ci.yaml --out {d}/o",
       3,
       "ci.yaml"},
      // ---- options (exit 2 naming the option)
      {"opt_friction_nan", {}, kPlan + "--friction nan", 2, "--friction"},
      {"opt_voxel_nan", {}, kPlan + "--voxel nan", 2, "--voxel"},
      {"opt_seed_negative", {}, kPlan + "--seed -1", 2, "--seed"},
      {"opt_threads_negative", {}, kPlan + "--threads -3", 2, "--threads"},
      {"opt_pc_above_one", {}, kPlan + "--pc 5", 2, "--pc"},
      {"opt_pm_negative", {}, kPlan + "--pm -1", 2, "--pm"},
      {"opt_population_huge", {}, kPlan + "--population 100000000", 2, "--population"},
      {"opt_evaluations_negative", {}, kPlan + "--evaluations -5", 2, "--evaluations"},
      {"opt_evaluations_huge", {}, kPlan + "--evaluations 1000000000000", 2, "--evaluations"},
      {"opt_generations_huge", {}, kPlan + "--generations 1000000000", 2, "--generations"},
      {"opt_fx_inf", {}, kPlan + "--fx inf --fy 525 --cx 320 --cy 240", 2, "--fx"},
      {"opt_fx_alone", {}, kPlan + "--fx 525", 2, "together"},
      {"opt_plane_dist_nan", {}, kPlan + "--plane-dist nan", 2, "--plane-dist"},
      {"opt_top_huge", {}, kPlan + "--top 1000", 2, "--top"},
      {"opt_candidates_huge", {}, kPlan + "--candidates 1000000", 2, "--candidates"},
      {"opt_depth_scale_zero", {}, kPlan + "--depth-scale 0", 2, "--depth-scale"},
      {"opt_depth_scale_nan", {}, kPlan + "--depth-scale nan", 2, "--depth-scale"},
      {"opt_crop_reversed", {}, kPlan + "--crop 1,1,1,0,0,0", 2, "--crop"},
      {"opt_up_zero", {}, kPlan + "--up 0,0,0", 2, "--up"},
      {"opt_object_unknown", {}, kPlan + "--object 99", 2, "object"},
      {"opt_object_pixel_outside", {}, kPlan + "--object-pixel 5000,5000", 2, "5000"},
      {"opt_hand_unknown", {}, kPlan + "--hand nosuchhand", 2, "unknown hand 'nosuchhand'"},
      {"opt_max_range_negative", {}, kPlan + "--max-range -1", 2, "--max-range"},
      {"opt_time_limit_nan", {}, kPlan + "--time-limit nan", 2, "--time-limit"},
      {"opt_restarts_zero", {}, kPlan + "--restarts 0", 2, "--restarts"},
      {"opt_not_a_number", {}, kPlan + "--friction abc", 2, "--friction"},
      {"opt_unknown", {}, kPlan + "--frobnicate 3", 2, "frobnicate"},
      {"opt_no_command", {}, "", 2, "subcommand"},
      // ---- --config files
      {"cfg_list_key", {{"c.yaml", "[a, b]: 1\n"}}, kPlan + "--config {d}/c.yaml", 2, "plain word"},
      {"cfg_unknown_option",
       {{"c.yaml", "frobnicate: 3\n"}},
       kPlan + "--config {d}/c.yaml",
       2,
       "unknown option 'frobnicate'"},
      {"cfg_malformed", {{"c.yaml", "seed: [1\n"}}, kPlan + "--config {d}/c.yaml", 2, "malformed YAML"},
      {"cfg_map_value", {{"c.yaml", "seed: {a: 1}\n"}}, kPlan + "--config {d}/c.yaml", 2, "'seed'"},
      {"cfg_directory", {{"c.yaml/keep", "x"}}, kPlan + "--config {d}/c.yaml", 3, "found a directory"},
      {"cfg_missing", {}, kPlan + "--config {d}/c.yaml", 3, "c.yaml"},
      {"cfg_seed_list", {{"c.yaml", "seed: [1, 2]\n"}}, kPlan + "--config {d}/c.yaml", 2, "seed"},
      {"cfg_friction_nan", {{"c.yaml", "friction: .nan\n"}}, kPlan + "--config {d}/c.yaml", 2, "friction"},
      {"cfg_top_level_list", {{"c.yaml", "- seed\n- 3\n"}}, kPlan + "--config {d}/c.yaml", 2, "expected a map"},
      {"cfg_nested_list", {{"c.yaml", "up: [[0, 0], 1, 2]\n"}}, kPlan + "--config {d}/c.yaml", 2, "'up'"},
      {"cfg_fuzz_bad_key",
       {{"c.yaml", "@" + src + "/tests/fuzz/regressions/config/crash-3f2a16fba45f"}},
       kPlan + "--config {d}/c.yaml",
       2,
       "c.yaml"},
      // ---- hands (hands --check and plan agree: exit 3 naming the file)
      {"hand_cycle", cyclic_hand(), "hands {d}/h.yaml --check", 3, "parallel.urdf"},
      {"hand_nan_box", hand("urdf", "<box size=\"0.02 0.018 0.054\"/>", "<box size=\"nan 0.018 0.054\"/>"),
       "hands {d}/h.yaml --check", 3, "Unable to parse component [nan]"},
      {"hand_huge_box", hand("urdf", "<box size=\"0.02 0.018 0.054\"/>", "<box size=\"20 18 54\"/>"),
       "hands {d}/h.yaml --check", 3, "metres, not millimetres"},
      {"hand_negative_box", hand("urdf", "<box size=\"0.02 0.018 0.054\"/>", "<box size=\"-0.02 0.018 0.054\"/>"),
       "hands {d}/h.yaml --check", 3, "parallel.urdf"},
      {"hand_far_shape", hand("urdf", "<origin xyz=\"0 0.0095 0.027\"", "<origin xyz=\"2e34 0.0095 0.027\""),
       "hands {d}/h.yaml --check", 3, "at most 2 m"},
      {"hand_far_contact", hand("yaml", "position: [0, 0.0005, 0.025]", "position: [0, 5, 0.025]"),
       "hands {d}/h.yaml --check", 3, "a contact position lies 5 m"},
      {"hand_reversed_dof", hand("yaml", "limits: [0, 0.04]", "limits: [0.04, 0]"), "hands {d}/h.yaml --check", 3,
       "lower limit above the upper limit"},
      {"hand_nan_dof", hand("yaml", "limits: [0, 0.04]", "limits: [0, .nan]"), "hands {d}/h.yaml --check", 3,
       "not a finite number"},
      {"hand_reversed_joint", hand("urdf", "lower=\"0\" upper=\"0.04\"", "lower=\"0.04\" upper=\"0\""),
       "hands {d}/h.yaml --check", 3, "lower limit above the upper limit"},
      {"hand_zero_axis", hand("urdf", "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 0 0\"/>"), "hands {d}/h.yaml --check", 3,
       "zero axis"},
      {"hand_zero_approach", hand("yaml", "direction: [0, 0, 1]", "direction: [0, 0, 0]"), "hands {d}/h.yaml --check",
       3, "non-zero"},
      {"hand_nan_approach", hand("yaml", "position: [0, 0, 0.1034]", "position: [0, .inf, 0.1034]"),
       "hands {d}/h.yaml --check", 3, "approach.position"},
      {"hand_missing_urdf", hand("yaml", "urdf: parallel.urdf", "urdf: nowhere.urdf"), "hands {d}/h.yaml --check", 3,
       "nowhere.urdf"},
      {"hand_not_a_hand", {{"h.yaml", "name: x\n"}}, "hands {d}/h.yaml --check", 3, "graspga.hand/1"},
      {"hand_contact_unknown_link",
       hand("yaml", "{link: left_finger, position: [0, 0.0005, 0.025]", "{link: thumb, position: [0, 0.0005, 0.025]"),
       "hands {d}/h.yaml --check", 3, "link 'thumb'"},
      {"hand_nan_ratio", hand("yaml", "{joint: left_finger_joint, ratio: 1", "{joint: left_finger_joint, ratio: .nan"),
       "hands {d}/h.yaml --check", 3, "not a finite number"},
      {"hand_reversed_amplitudes", hand("yaml", "- [-4, 4]", "- [4, -4]"), "hands {d}/h.yaml --check", 3,
       "lower above upper"},
      {"hand_zero_eigengrasp", hand("yaml", "- [0.01]", "- [0]"), "hands {d}/h.yaml --check", 3, "is zero"},
      {"hand_unknown_joint", hand("yaml", "{joint: left_finger_joint,", "{joint: elbow,"), "hands {d}/h.yaml --check",
       3, "joint 'elbow'"},
      {"hand_malformed_urdf", hand("urdf", "</robot>", "<robot"), "hands {d}/h.yaml --check", 3, "parallel.urdf"},
      {"hand_zero_normal", hand("yaml", "normal: [0, -1, 0]", "normal: [0, 0, 0]"), "hands {d}/h.yaml --check", 3,
       "zero normal"},
      {"hand_plan_agrees", cyclic_hand(), kPlan + "--hand {d}/h.yaml", 3, "parallel.urdf"},
      {"hand_plan_nan_box", hand("urdf", "<box size=\"0.02 0.018 0.054\"/>", "<box size=\"nan 0.018 0.054\"/>"),
       kPlan + "--hand {d}/h.yaml", 3, "Unable to parse component [nan]"},
      {"hand_bad_file_on_path_is_skipped",
       {{"broken.yaml", "format: graspga.hand/1\nname: [\n"}},
       "hands",
       0,
       "does not load",
       "GRASPGA_HAND_PATH={d}"},
      {"hand_fifo_on_path_is_skipped", {{"fifo.yaml", "#fifo"}}, "hands", 0, "parallel", "GRASPGA_HAND_PATH={d}"},
      // ---- output folders (exit 7 naming the file, before any work)
      {"out_foreign_files",
       {{"o/labels.png", "ground truth"}, {"o/object_0.obj", "v 0 0 0\n"}},
       "segment {s}/depth.png --out {d}/o",
       7,
       "labels.png, object_0.obj"},
      {"out_foreign_grasps", {{"o/grasps.json", "{}"}}, kPlan, 7, "grasps.json: exists and was not written by graspga"},
      {"out_is_a_file", {{"o", "a file"}}, "segment {s}/depth.png --out {d}/o", 7, "not a folder"},
      {"out_cannot_be_created", {}, "segment {s}/depth.png --out /proc/graspga-no/o", 7, "cannot create"},
      {"out_config_is_an_output",
       {{"o/grasps.json", "seed: 3\n"}, {"o/.graspga-outputs", "grasps.json\n"}},
       kPlan + "--config {d}/o/grasps.json",
       7,
       "is an input of this command"},
      {"out_input_is_an_output",
       {{"o/object_0.obj", "@" + src + "/data/samples/glass/object_0.obj"}, {"o/.graspga-outputs", "object_0.obj\n"}},
       "segment {d}/o/object_0.obj --out {d}/o",
       7,
       "is an input of this command"},
      {"out_score_picture_is_the_object",
       {{"m.obj", "@" + src + "/data/samples/glass/object_0.obj"}},
       "score {d}/m.obj --hand parallel --pose 0,0,0.3,0,0,0,1 --dofs 0.02 --picture {d}/m.obj",
       7,
       "refusing to overwrite it"},
      // Several views (docs/multiview.md): the glass sample twice, with poses that are wrong.
      {"mv_tum_fewer_poses", {{"t.txt", "0 0 0 0 0 0 0 1\n"}}, kMv + "--poses {d}/t.txt", 3, "1 pose for 2 views"},
      {"mv_tum_more_poses_no_stamps",
       {{"t.txt", "0 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n"}},
       kMv + "--poses {d}/t.txt",
       3,
       "cannot tell which pose is whose"},
      {"mv_tum_nan", {{"t.txt", "0 0 0 0 0 0 0 1\n1 nan 0 0 0 0 0 1\n"}}, kMv + "--poses {d}/t.txt", 3, "t.txt:2"},
      {"mv_tum_not_unit", {{"t.txt", "0 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 2\n"}}, kMv + "--poses {d}/t.txt", 3, "norm is 2"},
      {"mv_tum_words", {{"t.txt", "0 0 0 0 0 0 0 1\n1 a b c d e f g\n"}}, kMv + "--poses {d}/t.txt", 3, "TUM"},
      {"mv_matrix_scaled",
       {{"a.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"}, {"b.txt", "2 0 0 0\n0 2 0 0\n0 0 2 0\n0 0 0 1\n"}},
       kMv + "--poses {d}/a.txt,{d}/b.txt",
       3,
       "not rigid"},
      {"mv_matrix_reflection",
       {{"a.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"}, {"b.txt", "-1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"}},
       kMv + "--poses {d}/a.txt,{d}/b.txt",
       3,
       "reflection"},
      {"mv_matrix_short",
       {{"a.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n"}, {"b.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"}},
       kMv + "--poses {d}/a.txt,{d}/b.txt",
       3,
       "found 12 numbers"},
      {"mv_matrix_last_row",
       {{"a.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 1 1\n"}, {"b.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"}},
       kMv + "--poses {d}/a.txt,{d}/b.txt",
       3,
       "last row"},
      {"mv_yaml_no_pose",
       {{"a.yaml", "X_WC: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n"}, {"b.yaml", "pose: 3\n"}},
       kMv + "--poses {d}/a.yaml,{d}/b.yaml",
       3,
       "expected X_WC"},
      {"mv_pose_file_count",
       {{"a.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"},
        {"b.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"},
        {"c.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"}},
       kMv + "--poses {d}/a.txt,{d}/b.txt,{d}/c.txt",
       3,
       "3 pose files for 2 views"},
      {"mv_no_overlap",
       {{"t.txt", "0 0 0 0 0 0 0 1\n1 3 0 0 0 0 0 1\n"}},
       kMv + "--poses {d}/t.txt",
       3,
       "does not overlap"},
      {"mv_no_pose_at_all", {}, kMv, 3, "no camera pose for this view"},
      {"mv_pcd_without_viewpoint",
       {{"a.pcd", kNoViewpointPcd}, {"b.pcd", kNoViewpointPcd}},
       "segment {d}/a.pcd {d}/b.pcd --out {d}/o",
       3,
       "without VIEWPOINT"},
      {"mv_pcd_identity_viewpoints",
       {{"a.pcd", xyz_pcd("3", "ascii", "0 0 1\n0 0.1 1\n0.1 0 1\n")},
        {"b.pcd", xyz_pcd("3", "ascii", "0 0 1\n0 0.1 1\n0.1 0 1\n")}},
       "segment {d}/a.pcd {d}/b.pcd --out {d}/o",
       3,
       "identity VIEWPOINT"},
      {"mv_poses_for_one_view",
       {{"t.txt", "0 0 0 0 0 0 0 1\n"}},
       "segment {s}/depth.png --poses {d}/t.txt --out {d}/o",
       2,
       "--poses is for several views"},
      {"mv_rgb_for_several", {}, kMv + "--rgb {s}/rgb.png", 2, "--rgb names one colour image"},
      {"eval_foreign_results",
       {{"o/results.csv", "mine"}},
       "evaluate --out {d}/o --objects glass --poses 1 --views 1",
       7,
       "results.csv"},
  };
  return c;
}

std::string expand(std::string s, const std::string& d) {
  const std::string sample = std::string(GRASPGA_SOURCE_DIR) + "/data/samples/glass";
  for (std::size_t at; (at = s.find("{d}")) != std::string::npos;) s.replace(at, 3, d);
  for (std::size_t at; (at = s.find("{s}")) != std::string::npos;) s.replace(at, 3, sample);
  return s;
}

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, GivesItsExitCodeAndNamesTheProblem) {
  const BadCase& c = GetParam();
  const std::string d = test::temp_dir("bad_" + c.name);
  for (const auto& [name, content] : c.files) {
    const fs::path p = fs::path(d) / name;
    fs::create_directories(p.parent_path());
    if (name.size() > 5 && name.compare(name.size() - 5, 5, "/keep") == 0) continue;  // a folder
    if (c.name.find("fifo") != std::string::npos) {
      ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
      continue;
    }
    // "@path": a copy of that file; "@@path": of its bytes after the first (the fuzz corpus's
    // format selector).
    std::string bytes = content;
    if (content.rfind("@@", 0) == 0)
      bytes = read_text(content.substr(2)).substr(1);
    else if (content.rfind('@', 0) == 0)
      bytes = read_text(content.substr(1));
    std::ofstream(p, std::ios::binary) << bytes;
  }
  // A time limit (a hang fails) and, unless sanitized (ASan reserves terabytes of address
  // space), 4 GiB of address space (an unbounded allocation fails).
  std::string cmd = "cd " + d + " && ";
#ifndef GRASPGA_SANITIZED
  cmd += "ulimit -v 4194304 && ";
#endif
  cmd += (c.env.empty() ? "" : "env " + expand(c.env, d) + " ") + "timeout -s KILL 120 " + test::bin("graspga") + " " +
         expand(c.args, d) + " 2>&1";
  test::ProgramRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.out;
  EXPECT_NE(r.out.find(expand(c.message, d)), std::string::npos)
      << "expected the message to contain '" << c.message << "'; got:\n"
      << r.out;
  EXPECT_EQ(r.out.find("internal error"), std::string::npos) << r.out;
  fs::remove_all(d);
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<BadCase>& i) { return i.param.name; });

TEST(BadInput, TheCorpusHasAHundredCasesAcrossEveryInputKind) {
  const auto all = cases();
  EXPECT_GE(all.size(), 100u);
  std::map<std::string, int> kinds;
  for (const auto& c : all) ++kinds[c.name.substr(0, c.name.find('_'))];
  for (const char* k : {"pcd", "ply", "obj", "stl", "depth", "rgb", "ci", "opt", "cfg", "hand", "out", "mv"})
    EXPECT_GE(kinds[k], 1) << k;
}

}  // namespace
}  // namespace graspga
