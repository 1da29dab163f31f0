#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <optional>

#include "graspga/core/error.hpp"
#include "graspga/perception/input.hpp"
#include "graspga/perception/io.hpp"
#include "test_support.hpp"

namespace graspga {
namespace {

std::optional<ErrorKind> code_of(const std::function<void()>& f, std::string* message = nullptr) {
  try {
    f();
  } catch (const Error& e) {
    if (message) *message = e.what();
    return e.kind();
  }
  return std::nullopt;
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

Cloud small_cloud(bool organized) {
  Cloud c;
  c.width = organized ? 4 : 12;
  c.height = organized ? 3 : 1;
  for (int i = 0; i < 12; ++i) c.points.emplace_back(0.01f * i, -0.02f * i, 0.5f + 0.001f * i);
  c.points[5] = Eigen::Vector3f::Constant(std::nanf(""));
  for (int i = 0; i < 12; ++i) c.colors.push_back({static_cast<std::uint8_t>(10 * i), 20, 30});
  return c;
}

TEST(Io, CompressedPcdRoundTripKeepsGridNanAndColour) {
  const std::string dir = test::temp_dir("io_rt");
  const Cloud c = small_cloud(true);
  save_cloud_pcd(dir + "/c.pcd", c);
  const Cloud r = load_cloud(dir + "/c.pcd");
  ASSERT_EQ(r.width, 4);
  ASSERT_EQ(r.height, 3);
  ASSERT_TRUE(r.has_colors());
  EXPECT_FALSE(is_finite(r.points[5]));
  for (int i = 0; i < 12; ++i) {
    if (i == 5) continue;
    EXPECT_FLOAT_EQ(r.points[i].x(), c.points[i].x());
    EXPECT_EQ(r.colors[i][0], c.colors[i][0]);
  }
}

TEST(Io, PcdWrittenAsPclWritesEachPointType) {
  // The fields of PCL's point types, in their order, LZF-compressed columns; read back whole.
  const std::string dir = test::temp_dir("io_types");
  Cloud c = small_cloud(false);
  for (std::size_t i = 0; i < c.size(); ++i) c.normals.emplace_back(0.f, 0.6f, -0.8f);
  const struct {
    bool colours, normals;
    const char* fields;
  } cases[] = {{true, true, "FIELDS x y z rgb normal_x normal_y normal_z curvature\n"},
               {true, false, "FIELDS x y z rgba\n"},
               {false, true, "FIELDS x y z normal_x normal_y normal_z curvature\n"},
               {false, false, "FIELDS x y z\n"}};
  for (const auto& k : cases) {
    Cloud w = c;
    if (!k.colours) w.colors.clear();
    if (!k.normals) w.normals.clear();
    const std::string path = dir + "/t.pcd";
    save_cloud_pcd(path, w);
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    EXPECT_NE(bytes.find(k.fields), std::string::npos) << k.fields;
    EXPECT_NE(bytes.find("DATA binary_compressed\n"), std::string::npos);
    const Cloud r = load_cloud(path);
    ASSERT_EQ(r.size(), w.size());
    EXPECT_EQ(r.has_colors(), k.colours);
    EXPECT_EQ(r.has_normals(), k.normals);
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (i == 5) {
        EXPECT_FALSE(is_finite(r.points[i]));
        continue;
      }
      EXPECT_EQ(r.points[i], w.points[i]) << i;
      if (k.colours) {
        EXPECT_EQ(r.colors[i], w.colors[i]) << i;
      }
      if (k.normals) {
        EXPECT_EQ(r.normals[i], w.normals[i]) << i;
      }
    }
  }
  std::vector<std::uint16_t> labels(c.size());
  for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = static_cast<std::uint16_t>(1000 + i);
  save_labeled_pcd(dir + "/l.pcd", c, labels);
  std::ifstream in(dir + "/l.pcd", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(bytes.find("FIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\n"), std::string::npos);
  EXPECT_EQ(load_cloud(dir + "/l.pcd").size(), c.size());
  // An empty cloud: a header and no points, which loads as an empty cloud.
  save_cloud_pcd(dir + "/e.pcd", Cloud{});
  EXPECT_TRUE(load_cloud(dir + "/e.pcd").empty());
}

TEST(Io, AsciiAndBinaryPcdWithNormalsLoad) {
  const std::string dir = test::temp_dir("io_ascii");
  write_text(dir + "/a.pcd",
             "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z normal_x normal_y normal_z\nSIZE 4 4 4 4 4 4\nTYPE F F F F F F\n"
             "COUNT 1 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
             "0.1 0.2 0.3 0 0 -1\nnan nan nan 0 0 1\n");
  const Cloud a = load_cloud(dir + "/a.pcd");
  ASSERT_EQ(a.size(), 2u);
  ASSERT_TRUE(a.has_normals());
  EXPECT_FLOAT_EQ(a.points[0].y(), 0.2f);
  EXPECT_FLOAT_EQ(a.normals[0].z(), -1.f);
  EXPECT_EQ(a.count_finite(), 1u);
  // binary, doubles
  std::string header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary\n";
  double xyz[3] = {1.5, -2.5, 3.25};
  std::ofstream(dir + "/b.pcd", std::ios::binary) << header << std::string(reinterpret_cast<char*>(xyz), sizeof xyz);
  const Cloud b = load_cloud(dir + "/b.pcd");
  ASSERT_EQ(b.size(), 1u);
  EXPECT_FLOAT_EQ(b.points[0].z(), 3.25f);
}

TEST(Io, PlyCloudLoads) {
  const std::string dir = test::temp_dir("io_ply");
  write_text(
      dir + "/p.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
      "0 0 1\n0.1 0 1\n0 0.1 1\n");
  const Cloud p = load_cloud(dir + "/p.ply");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_FLOAT_EQ(p.points[1].x(), 0.1f);
  // Colours and normals, binary little-endian.
  std::string body;
  auto put = [&](const void* v, std::size_t n) { body.append(static_cast<const char*>(v), n); };
  for (int i = 0; i < 2; ++i) {
    const float xyz[3] = {0.5f * i, 0, 1}, n[3] = {0, 0, -1};
    const unsigned char rgb[3] = {10, 20, static_cast<unsigned char>(30 + i)};
    put(xyz, 12);
    put(rgb, 3);
    put(n, 12);
  }
  write_text(dir + "/c.ply",
             "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
             "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nproperty float nx\n"
             "property float ny\nproperty float nz\nend_header\n" +
                 body);
  const Cloud c = load_cloud(dir + "/c.ply");
  ASSERT_EQ(c.size(), 2u);
  ASSERT_TRUE(c.has_colors());
  ASSERT_TRUE(c.has_normals());
  EXPECT_EQ(c.colors[1][2], 31);
  EXPECT_FLOAT_EQ(c.normals[0].z(), -1.f);
  EXPECT_FLOAT_EQ(c.points[1].x(), 0.5f);
}

TEST(Io, MalformedPlyCloudsAreRefusedNotCrashed) {
  // Issue 18: PCL's PLY reader aborted on an assertion in its colour callback. The checked
  // reader refuses each of these with kBadInput.
  const std::string dir = test::temp_dir("io_badply");
  const std::string head =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1000000\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  write_text(dir + "/short.ply", head + std::string(40, '\x01'));
  write_text(dir + "/type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n1\n");
  write_text(dir + "/noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n");
  write_text(dir + "/format.ply", "ply\nformat utf8 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n");
  write_text(dir + "/noxyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float q\nend_header\n1\n");
  for (const char* f : {"short.ply", "type.ply", "noend.ply", "format.ply", "noxyz.ply"}) {
    std::string msg;
    EXPECT_EQ(code_of([&] { load_cloud(dir + "/" + f); }, &msg), ErrorKind::kBadInput) << f;
    EXPECT_NE(msg.find(f), std::string::npos) << msg;
  }
}

TEST(Io, BadInputsGiveTheDocumentedCode) {
  const std::string dir = test::temp_dir("io_bad");
  std::string msg;
  write_text(dir + "/empty.pcd", "");
  EXPECT_EQ(code_of([&] { load_cloud(dir + "/empty.pcd"); }, &msg), ErrorKind::kBadInput);
  EXPECT_NE(msg.find("empty"), std::string::npos) << msg;

  EXPECT_EQ(code_of([&] { load_cloud(dir + "/missing.pcd"); }, &msg), ErrorKind::kBadInput);
  EXPECT_NE(msg.find("not found"), std::string::npos) << msg;

  write_text(dir + "/text.pcd", "hello, I am not a point cloud\n");
  EXPECT_EQ(code_of([&] { load_cloud(dir + "/text.pcd"); }, &msg), ErrorKind::kBadInput);

  // Truncated: binary and ascii bodies shorter than the header says.
  Cloud c = small_cloud(false);
  save_cloud_pcd(dir + "/full.pcd", c);
  std::ifstream in(dir + "/full.pcd", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  write_text(dir + "/trunc.pcd", bytes.substr(0, bytes.size() - 40));
  EXPECT_EQ(code_of([&] { load_cloud(dir + "/trunc.pcd"); }, &msg), ErrorKind::kBadInput) << msg;
  write_text(dir + "/trunc_ascii.pcd",
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 5\nHEIGHT 1\nPOINTS 5\nDATA "
             "ascii\n0 0 1\n0 1 1\n");
  EXPECT_EQ(code_of([&] { load_cloud(dir + "/trunc_ascii.pcd"); }, &msg), ErrorKind::kBadInput) << msg;

  // A cloud of NaNs loads, and segmentation says it is empty.
  write_text(dir + "/nan.pcd",
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n"
             "nan nan nan\nnan nan nan\nnan nan nan\n");
  const Cloud nan = load_cloud(dir + "/nan.pcd");
  EXPECT_EQ(nan.count_finite(), 0u);

  EXPECT_EQ(code_of([&] { input_kind(dir + "/x.xyz"); }), ErrorKind::kBadInput);
  std::filesystem::create_directories(dir + "/folder.pcd");
  EXPECT_EQ(code_of([&] { load_cloud(dir + "/folder.pcd"); }, &msg), ErrorKind::kBadInput);
  EXPECT_NE(msg.find("directory"), std::string::npos) << msg;
}

TEST(Io, MalformedPcdHeadersAreRefusedBeforePclSeesThem) {
  const std::string dir = test::temp_dir("io_pcd_header");
  struct Case {
    const char* name;
    std::string bytes;
    const char* needle;
  };
  const std::string good =
      "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n";
  const std::uint32_t zero_sizes[2] = {0, 0}, bad_sizes[2] = {16, 999};
  const std::vector<Case> cases = {
      // PCL's reader segfaulted on this one (a header that merely contains FIELDS and DATA).
      {"words", " .Pg\nS7\nFIELDSS rDATA biYnF r", "unknown header line"},
      {"no_data", "# a comment, then nothing", "no DATA line"},
      {"keyword", " .Pg\nS7\nFIELDS x\nDATA ascii\n", "unknown header line"},
      // 1.3 KB declaring 100,000,000 values per point: PCL allocated 3.9 GB before failing.
      {"count",
       "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 100000000\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary\n" +
           std::string(1300, '\0'),
       "COUNT of field 'z'"},
      {"count_truncated",
       "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 60000\nWIDTH 1000\nHEIGHT 1\nPOINTS 1000\n"
       "DATA binary\n" +
           std::string(1300, '\0'),
       "truncated"},
      // PCL segfaulted on binary_compressed with both sizes 0.
      {"compressed_zero", good + "DATA binary_compressed\n" + std::string(reinterpret_cast<const char*>(zero_sizes), 8),
       "compressed data of 0 bytes"},
      {"compressed_sizes",
       good + "DATA binary_compressed\n" + std::string(reinterpret_cast<const char*>(bad_sizes), 8) +
           std::string(16, '\1'),
       "unpacks to 999 bytes"},
      {"size3", "FIELDS x y z\nSIZE 4 3 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
       "SIZE of field 'y'"},
      {"float2", "FIELDS x y z\nSIZE 4 2 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
       "a float of 2 bytes"},
      {"type", "FIELDS x y z\nSIZE 4 4 4\nTYPE F Q F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
       "TYPE of field 'y'"},
      {"lengths", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
       "SIZE has 2 entries"},
      {"grid", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 2\nPOINTS 5\nDATA ascii\n1 2 3\n",
       "is not POINTS"},
      {"width", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH -3\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
       "WIDTH expects one whole number"},
      {"binary_truncated", good + "DATA binary\n" + std::string(20, '\0'), "truncated"},
      {"ascii_truncated",
       "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1000000\nHEIGHT 1\nPOINTS 1000000\nDATA ascii\n1 2 3\n",
       "truncated"},
      {"viewpoint",
       "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 nan 0 0 0\nPOINTS 1\n"
       "DATA ascii\n1 2 3\n",
       "VIEWPOINT value 'nan'"},
      {"data", good + "DATA zipped\n", "DATA expects ascii"},
      {"no_points", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3\n", "no POINTS line"},
  };
  for (const auto& c : cases) {
    const std::string path = dir + "/" + c.name + ".pcd";
    write_text(path, c.bytes);
    std::string msg;
    EXPECT_EQ(code_of([&] { load_cloud(path); }, &msg), ErrorKind::kBadInput) << c.name;
    EXPECT_NE(msg.find(c.needle), std::string::npos) << c.name << ": " << msg;
    EXPECT_NE(msg.find(path), std::string::npos) << c.name << ": " << msg;
  }
  // A valid header with no points is an empty cloud, not PCL's crash.
  write_text(dir + "/empty.pcd",
             "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA binary_compressed\n" +
                 std::string(reinterpret_cast<const char*>(zero_sizes), 8));
  EXPECT_TRUE(load_cloud(dir + "/empty.pcd").empty());
  // And the good header with its data still loads.
  const float xyz[6] = {1, 2, 3, 4, 5, 6};
  write_text(dir + "/good.pcd", good + "DATA binary\n" + std::string(reinterpret_cast<const char*>(xyz), sizeof xyz));
  const Cloud g = load_cloud(dir + "/good.pcd");
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g.points[1].z(), 6.0f);
}

TEST(Io, ColourImageAsDepthIsRefused) {
  const std::string dir = test::temp_dir("io_depth");
  RgbImage rgb;
  rgb.width = 8;
  rgb.height = 6;
  rgb.pixels.assign(48, Rgb8{1, 2, 3});
  save_rgb_png(dir + "/rgb.png", rgb);
  std::string msg;
  EXPECT_EQ(code_of([&] { load_depth_image(dir + "/rgb.png"); }, &msg), ErrorKind::kBadInput);
  EXPECT_NE(msg.find("colour"), std::string::npos) << msg;
  // 8-bit grey
  std::vector<std::uint16_t> dummy(48, 1);
  write_text(dir + "/junk.png", "\x89PNG but not really");
  EXPECT_EQ(code_of([&] { load_depth_image(dir + "/junk.png"); }, &msg), ErrorKind::kBadInput);
}

TEST(Io, DepthImageNeedsMatchingIntrinsics) {
  const std::string dir = test::temp_dir("io_k");
  DepthImage d;
  d.width = 8;
  d.height = 6;
  d.depth_m.assign(48, 0.7f);
  save_depth_png_mm(dir + "/d.png", d);
  InputSpec spec;
  spec.path = dir + "/d.png";
  std::string msg;
  EXPECT_EQ(code_of([&] { load_input(spec); }, &msg), ErrorKind::kBadInput);
  EXPECT_NE(msg.find("intrinsics"), std::string::npos) << msg;
  CameraIntrinsics K;
  K.fx = K.fy = 10;
  K.cx = 3.5;
  K.cy = 2.5;
  K.width = 16;
  K.height = 12;
  save_camera_info_yaml(dir + "/k.yaml", K, "t");
  spec.intrinsics_path = dir + "/k.yaml";
  EXPECT_EQ(code_of([&] { load_input(spec); }, &msg), ErrorKind::kBadInput);
  EXPECT_NE(msg.find("16x12"), std::string::npos) << msg;
  K.width = 8;
  K.height = 6;
  save_camera_info_yaml(dir + "/k.yaml", K, "t");
  const LoadedInput in = load_input(spec);
  EXPECT_EQ(in.cloud.width, 8);
  EXPECT_NEAR(in.cloud.points[0].z(), 0.7f, 1e-6);
}

}  // namespace
}  // namespace graspga
