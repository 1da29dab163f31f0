// The image readers against files written by the codec libraries directly (not by graspga's
// own writer), so that byte order, channel order, tiles and bit depths are checked against
// an independent writer.
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <gtest/gtest.h>
#include <jpeglib.h>
#include <tiffio.h>

#include <cstdio>
#include <vector>

#include "graspga/core/error.hpp"
#include "graspga/perception/io.hpp"
#include "test_support.hpp"

namespace graspga {
namespace {

constexpr int kW = 37, kH = 23;  // odd sides: rows are not multiples of anything

std::uint16_t depth_mm(int u, int v) { return static_cast<std::uint16_t>(400 + 1500 * u + 37 * v); }  // to 55k

/// depth_mm in metres, row by row.
std::vector<float> depth_m() {
  std::vector<float> z(kW * kH);
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) z[v * kW + u] = depth_mm(u, v) / 1000.f;
  return z;
}

void write_tiff(const std::string& path, int bits, int format, bool tiled) {
  TIFF* t = TIFFOpen(path.c_str(), "w");
  ASSERT_NE(t, nullptr);
  TIFFSetField(t, TIFFTAG_IMAGEWIDTH, kW);
  TIFFSetField(t, TIFFTAG_IMAGELENGTH, kH);
  TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, bits);
  TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1);
  TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, format);
  TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
  TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  TIFFSetField(t, TIFFTAG_COMPRESSION, COMPRESSION_ADOBE_DEFLATE);
  auto value = [&](int u, int v, void* out) {
    if (bits == 16) {
      const std::uint16_t d = depth_mm(u, v);
      std::memcpy(out, &d, 2);
    } else {
      const float d = depth_mm(u, v) / 1000.f;
      std::memcpy(out, &d, 4);
    }
  };
  const int bytes = bits / 8;
  if (tiled) {
    TIFFSetField(t, TIFFTAG_TILEWIDTH, 16);
    TIFFSetField(t, TIFFTAG_TILELENGTH, 16);
    std::vector<unsigned char> tile(16 * 16 * bytes);
    for (int y0 = 0; y0 < kH; y0 += 16)
      for (int x0 = 0; x0 < kW; x0 += 16) {
        std::fill(tile.begin(), tile.end(), 0);
        for (int y = 0; y < 16 && y0 + y < kH; ++y)
          for (int x = 0; x < 16 && x0 + x < kW; ++x) value(x0 + x, y0 + y, &tile[(y * 16 + x) * bytes]);
        ASSERT_GE(TIFFWriteTile(t, tile.data(), x0, y0, 0, 0), 0);
      }
  } else {
    TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, 5);
    std::vector<unsigned char> row(kW * bytes);
    for (int v = 0; v < kH; ++v) {
      for (int u = 0; u < kW; ++u) value(u, v, &row[u * bytes]);
      ASSERT_GE(TIFFWriteScanline(t, row.data(), v, 0), 0);
    }
  }
  TIFFClose(t);
}

void expect_depth(const DepthImage& d, const std::string& what) {
  ASSERT_EQ(d.width, kW) << what;
  ASSERT_EQ(d.height, kH) << what;
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u)
      ASSERT_NEAR(d.at(u, v), depth_mm(u, v) / 1000.f, 1e-5f) << what << " at " << u << "," << v;
}

TEST(ImageFormats, DepthFromPngTiffAndExrWrittenByTheirOwnLibraries) {
  const std::string dir = test::temp_dir("image_formats");
  // PNG: graspga's writer and reader agree, values above 32767 included (byte order).
  DepthImage d;
  d.width = kW;
  d.height = kH;
  d.depth_m = depth_m();
  save_depth_png_mm(dir + "/d.png", d);
  expect_depth(load_depth_image(dir + "/d.png"), "png");
  write_tiff(dir + "/strips16.tif", 16, SAMPLEFORMAT_UINT, false);
  expect_depth(load_depth_image(dir + "/strips16.tif"), "16-bit TIFF in strips");
  write_tiff(dir + "/tiles16.tif", 16, SAMPLEFORMAT_UINT, true);
  expect_depth(load_depth_image(dir + "/tiles16.tif"), "16-bit TIFF in tiles");
  write_tiff(dir + "/float.tif", 32, SAMPLEFORMAT_IEEEFP, false);
  expect_depth(load_depth_image(dir + "/float.tif"), "float TIFF");
  {  // a float EXR with one channel Z, its data window not at the origin
    Imf::Header header(Imath::Box2i({0, 0}, {kW + 9, kH + 9}), Imath::Box2i({5, 7}, {5 + kW - 1, 7 + kH - 1}));
    header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
    std::vector<float> z = depth_m();
    Imf::OutputFile out((dir + "/z.exr").c_str(), header);
    Imf::FrameBuffer fb;
    fb.insert("Z", Imf::Slice::Make(Imf::FLOAT, z.data(), header.dataWindow(), sizeof(float), sizeof(float) * kW));
    out.setFrameBuffer(fb);
    out.writePixels(kH);
  }
  expect_depth(load_depth_image(dir + "/z.exr"), "EXR");
}

TEST(ImageFormats, ColourFromPngAndJpegKeepsRedGreenBlue) {
  const std::string dir = test::temp_dir("image_formats_rgb");
  RgbImage rgb;
  rgb.width = kW;
  rgb.height = kH;
  rgb.pixels.resize(kW * kH);
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u)
      rgb.pixels[v * kW + u] =
          Rgb8{static_cast<std::uint8_t>(u < kW / 2 ? 220 : 10), 30, static_cast<std::uint8_t>(v < kH / 2 ? 200 : 40)};
  save_rgb_png(dir + "/c.png", rgb);
  const RgbImage png = load_rgb_image(dir + "/c.png");
  ASSERT_EQ(png.pixels.size(), rgb.pixels.size());
  EXPECT_EQ(png.pixels, rgb.pixels);
  {  // a JPEG written by libjpeg: red, green, blue in that order
    jpeg_compress_struct c;
    jpeg_error_mgr err;
    c.err = jpeg_std_error(&err);
    jpeg_create_compress(&c);
    std::FILE* f = std::fopen((dir + "/c.jpg").c_str(), "wb");
    ASSERT_NE(f, nullptr);
    jpeg_stdio_dest(&c, f);
    c.image_width = kW;
    c.image_height = kH;
    c.input_components = 3;
    c.in_color_space = JCS_RGB;
    jpeg_set_defaults(&c);
    jpeg_set_quality(&c, 98, TRUE);
    jpeg_start_compress(&c, TRUE);
    while (c.next_scanline < c.image_height) {
      JSAMPROW row = reinterpret_cast<JSAMPROW>(rgb.pixels.data() + c.next_scanline * kW);
      jpeg_write_scanlines(&c, &row, 1);
    }
    jpeg_finish_compress(&c);
    jpeg_destroy_compress(&c);
    std::fclose(f);
  }
  const RgbImage jpg = load_rgb_image(dir + "/c.jpg");
  ASSERT_EQ(jpg.width, kW);
  const Rgb8 corner = jpg.pixels[2 * kW + 2];  // top left: red 220, blue 200
  EXPECT_NEAR(corner[0], 220, 12);
  EXPECT_NEAR(corner[1], 30, 12);
  EXPECT_NEAR(corner[2], 200, 12);
  const Rgb8 far = jpg.pixels[(kH - 3) * kW + kW - 3];  // bottom right: red 10, blue 40
  EXPECT_NEAR(far[0], 10, 12);
  EXPECT_NEAR(far[2], 40, 12);
}

TEST(ImageFormats, AHugeDeclaredSizeIsRefusedBeforeAllocation) {
  const std::string dir = test::temp_dir("image_formats_huge");
  // A TIFF header that says 60000 x 60000 (3.6 G pixels) and holds no data.
  TIFF* t = TIFFOpen((dir + "/huge.tif").c_str(), "w");
  ASSERT_NE(t, nullptr);
  TIFFSetField(t, TIFFTAG_IMAGEWIDTH, 60000);
  TIFFSetField(t, TIFFTAG_IMAGELENGTH, 60000);
  TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 16);
  TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1);
  TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
  TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, 60000);
  std::vector<unsigned char> row(120000, 0);
  TIFFWriteScanline(t, row.data(), 0, 0);
  TIFFClose(t);
  try {
    load_depth_image(dir + "/huge.tif");
    FAIL() << "a 60000 x 60000 TIFF was read";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("60000x60000"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace graspga
