// The image decoders and the PNG encoder, on the codec libraries themselves (libpng,
// libtiff, libjpeg, OpenEXR). libpng and libjpeg report errors by longjmp: the functions
// that call them under setjmp hold only plain data, so a jump leaves nothing to destroy;
// the buffers and handles live in the callers' frames.
#include "image_codecs.hpp"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <jpeglib.h>
#include <png.h>
#include <tiffio.h>

#include <algorithm>
#include <csetjmp>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>

#include "graspga/core/error.hpp"

namespace graspga::detail {
namespace {

constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 28;
constexpr std::uint64_t kMaxSide = 65535;

/// The problem alone: the caller names the file and the image it was to be.
Error bad(const std::string& /*path*/, const std::string& what) { return Error(ErrorKind::kBadInput, what); }

void check_size(const std::string& path, std::uint64_t w, std::uint64_t h) {
  if (w == 0 || h == 0 || w > kMaxSide || h > kMaxSide || w * h > kMaxPixels)
    throw bad(path, "it says it is " + std::to_string(w) + "x" + std::to_string(h) +
                        " pixels (expected 1 to 65535 a side, at most 2^28 pixels)");
}

bool little_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File open_file(const std::string& path) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw Error(ErrorKind::kBadInput, "cannot open the file");
  return f;
}

// ---------------------------------------------------------------------------- PNG

struct PngMessage {
  char text[200] = {0};
};

void png_error_to_jump(png_structp png, png_const_charp msg) {
  auto* m = static_cast<PngMessage*>(png_get_error_ptr(png));
  std::snprintf(m->text, sizeof m->text, "%s", msg ? msg : "libpng error");
  png_longjmp(png, 1);
}
void png_ignore_warning(png_structp, png_const_charp) {}

struct PngShape {
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, channels = 0;
};

// Plain data only below (see the file's comment).
bool png_start(png_structp png, png_infop info, std::FILE* f, ImageDecode mode, bool swap, PngShape* s) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, f);
  png_set_user_limits(png, static_cast<png_uint_32>(kMaxSide), static_cast<png_uint_32>(kMaxSide));
  png_read_info(png, info);
  const int colour = png_get_color_type(png, info);
  const int depth = png_get_bit_depth(png, info);
  if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (mode == ImageDecode::kColour8) {
    if (depth == 16) png_set_strip_16(png);
    if (colour == PNG_COLOR_TYPE_GRAY || colour == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
    if (colour & PNG_COLOR_MASK_ALPHA) png_set_strip_alpha(png);
    png_set_bgr(png);
  } else if (depth == 16 && swap) {
    png_set_swap(png);  // PNG stores 16-bit samples big-endian
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  s->width = png_get_image_width(png, info);
  s->height = png_get_image_height(png, info);
  s->bit_depth = png_get_bit_depth(png, info);
  s->channels = png_get_channels(png, info);
  return true;
}

bool png_rows(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}

cv::Mat decode_png(const std::string& path, ImageDecode mode) {
  File f = open_file(path);
  PngMessage msg;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &msg, png_error_to_jump, png_ignore_warning);
  if (!png) throw bad(path, "libpng could not start");
  png_infop info = png_create_info_struct(png);
  struct Guard {
    png_structp* p;
    png_infop* i;
    ~Guard() { png_destroy_read_struct(p, i, nullptr); }
  } guard{&png, &info};
  if (!info) throw bad(path, "libpng could not start");
  PngShape s;
  if (!png_start(png, info, f.get(), mode, little_endian(), &s)) throw bad(path, msg.text);
  check_size(path, s.width, s.height);
  if ((s.bit_depth != 8 && s.bit_depth != 16) || s.channels < 1 || s.channels > 4)
    throw bad(path, "unsupported PNG layout (" + std::to_string(s.bit_depth) + "-bit, " + std::to_string(s.channels) +
                        " channels)");
  cv::Mat m(static_cast<int>(s.height), static_cast<int>(s.width),
            CV_MAKETYPE(s.bit_depth == 16 ? CV_16U : CV_8U, s.channels));
  std::vector<png_bytep> rows(s.height);
  for (png_uint_32 y = 0; y < s.height; ++y) rows[y] = m.ptr(static_cast<int>(y));
  if (!png_rows(png, info, rows.data())) throw bad(path, std::string(msg.text) + " (truncated or corrupt PNG)");
  return m;
}

void png_append(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + n);
}
void png_no_flush(png_structp) {}

bool png_encode(png_structp png, png_infop info, std::vector<unsigned char>* out, png_uint_32 w, png_uint_32 h,
                int bit_depth, int colour, bool swap, bool bgr, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, out, png_append, png_no_flush);
  png_set_IHDR(png, info, w, h, bit_depth, colour, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 1);     // fast, as OpenCV's default was
  png_set_compression_strategy(png, 3);  // zlib Z_RLE, as OpenCV's default was
  png_write_info(png, info);
  if (swap) png_set_swap(png);
  if (bgr) png_set_bgr(png);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

// ---------------------------------------------------------------------------- TIFF

thread_local std::string tiff_message;

void tiff_error(const char* module, const char* fmt, va_list ap) {
  char buf[300];
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  tiff_message = (module ? std::string(module) + ": " : std::string()) + buf;
}
void tiff_ignore_warning(const char*, const char*, va_list) {}

struct TiffCloser {
  void operator()(TIFF* t) const { TIFFClose(t); }
};

int tiff_cv_depth(int bits, int format) {
  if (format == SAMPLEFORMAT_IEEEFP) return bits == 32 ? CV_32F : bits == 64 ? CV_64F : -1;
  if (format == SAMPLEFORMAT_INT) return bits == 8 ? CV_8S : bits == 16 ? CV_16S : bits == 32 ? CV_32S : -1;
  if (format == SAMPLEFORMAT_UINT || format == SAMPLEFORMAT_VOID) return bits == 8 ? CV_8U : bits == 16 ? CV_16U : -1;
  return -1;
}

cv::Mat decode_tiff(const std::string& path, ImageDecode mode) {
  static std::once_flag once;
  std::call_once(once, [] {
    TIFFSetErrorHandler(tiff_error);
    TIFFSetWarningHandler(tiff_ignore_warning);
  });
  tiff_message = "not a TIFF libtiff can read";
  std::unique_ptr<TIFF, TiffCloser> t(TIFFOpen(path.c_str(), "r"));
  if (!t) throw bad(path, tiff_message);
  std::uint32_t w = 0, h = 0;
  std::uint16_t bits = 1, spp = 1, format = SAMPLEFORMAT_UINT, planar = PLANARCONFIG_CONTIG;
  TIFFGetField(t.get(), TIFFTAG_IMAGEWIDTH, &w);
  TIFFGetField(t.get(), TIFFTAG_IMAGELENGTH, &h);
  TIFFGetFieldDefaulted(t.get(), TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(t.get(), TIFFTAG_SAMPLESPERPIXEL, &spp);
  TIFFGetFieldDefaulted(t.get(), TIFFTAG_SAMPLEFORMAT, &format);
  TIFFGetFieldDefaulted(t.get(), TIFFTAG_PLANARCONFIG, &planar);
  check_size(path, w, h);
  const int depth = tiff_cv_depth(bits, format);
  const bool samples =
      mode == ImageDecode::kNative && depth >= 0 && spp >= 1 && spp <= 4 && (planar == PLANARCONFIG_CONTIG || spp == 1);
  if (!samples) {  // colour, or a layout only libtiff's RGBA interface reads: 8-bit colour
    if (mode == ImageDecode::kNative && spp == 1)
      throw bad(path, "unsupported TIFF samples (" + std::to_string(bits) + "-bit, sample format " +
                          std::to_string(format) + ")");
    std::vector<std::uint32_t> rgba(static_cast<std::size_t>(w) * h);
    tiff_message = "unsupported TIFF";
    if (!TIFFReadRGBAImageOriented(t.get(), w, h, rgba.data(), ORIENTATION_TOPLEFT, 0)) throw bad(path, tiff_message);
    cv::Mat m(static_cast<int>(h), static_cast<int>(w), CV_8UC3);
    for (std::uint32_t y = 0; y < h; ++y) {
      auto* row = m.ptr<cv::Vec3b>(static_cast<int>(y));
      for (std::uint32_t x = 0; x < w; ++x) {
        const std::uint32_t p = rgba[static_cast<std::size_t>(y) * w + x];
        row[x] = cv::Vec3b(static_cast<std::uint8_t>(TIFFGetB(p)), static_cast<std::uint8_t>(TIFFGetG(p)),
                           static_cast<std::uint8_t>(TIFFGetR(p)));
      }
    }
    return m;
  }
  cv::Mat m(static_cast<int>(h), static_cast<int>(w), CV_MAKETYPE(depth, spp));
  const std::size_t pixel = m.elemSize(), row_bytes = pixel * w;
  tiff_message = "corrupt TIFF data";
  if (TIFFIsTiled(t.get())) {
    std::uint32_t tw = 0, th = 0;
    TIFFGetField(t.get(), TIFFTAG_TILEWIDTH, &tw);
    TIFFGetField(t.get(), TIFFTAG_TILELENGTH, &th);
    const tmsize_t tile_bytes = TIFFTileSize(t.get());
    if (tw == 0 || th == 0 || tw > kMaxSide || th > kMaxSide || tile_bytes != static_cast<tmsize_t>(pixel * tw * th))
      throw bad(path, "unsupported TIFF tiles");
    std::vector<unsigned char> tile(static_cast<std::size_t>(tile_bytes));
    for (std::uint32_t y0 = 0; y0 < h; y0 += th)
      for (std::uint32_t x0 = 0; x0 < w; x0 += tw) {
        if (TIFFReadTile(t.get(), tile.data(), x0, y0, 0, 0) < 0) throw bad(path, tiff_message);
        const std::uint32_t cols = std::min(tw, w - x0), lines = std::min(th, h - y0);
        for (std::uint32_t y = 0; y < lines; ++y)
          std::memcpy(m.ptr(static_cast<int>(y0 + y)) + pixel * x0, tile.data() + pixel * tw * y, pixel * cols);
      }
  } else {
    if (TIFFScanlineSize(t.get()) != static_cast<tmsize_t>(row_bytes)) throw bad(path, "unsupported TIFF rows");
    for (std::uint32_t y = 0; y < h; ++y)
      if (TIFFReadScanline(t.get(), m.ptr(static_cast<int>(y)), y, 0) < 0) throw bad(path, tiff_message);
  }
  if (spp >= 3) {  // RGB(A) in the file; blue-green-red(-alpha) here, as everywhere else
    std::vector<int> from_to;
    for (int c = 0; c < spp; ++c) from_to.insert(from_to.end(), {c, c < 3 ? 2 - c : c});
    cv::Mat swapped(m.size(), m.type());
    cv::mixChannels(&m, 1, &swapped, 1, from_to.data(), static_cast<std::size_t>(spp));
    m = swapped;
  }
  return m;
}

// ---------------------------------------------------------------------------- EXR

cv::Mat decode_exr(const std::string& path, ImageDecode mode) {
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    const std::int64_t w = std::int64_t{dw.max.x} - dw.min.x + 1, h = std::int64_t{dw.max.y} - dw.min.y + 1;
    if (w <= 0 || h <= 0) throw bad(path, "an empty EXR data window");
    check_size(path, static_cast<std::uint64_t>(w), static_cast<std::uint64_t>(h));
    const Imf::ChannelList& channels = file.header().channels();
    std::vector<std::string> names;
    for (auto it = channels.begin(); it != channels.end(); ++it) names.emplace_back(it.name());
    auto has = [&](const char* n) { return channels.findChannel(n) != nullptr; };
    std::vector<std::string> take;  // in the output's channel order
    if (has("R") && has("G") && has("B"))
      take = {"B", "G", "R"};
    else if (names.size() == 1)
      take = names;
    else if (has("Y"))
      take = {"Y"};
    else if (has("Z"))
      take = {"Z"};
    else {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw bad(path, "an EXR with channels " + list + " (expected one channel, Y, Z, or R, G, B)");
    }
    cv::Mat m(static_cast<int>(h), static_cast<int>(w), CV_MAKETYPE(CV_32F, static_cast<int>(take.size())));
    Imf::FrameBuffer fb;
    const std::size_t xs = m.elemSize(), ys = m.step[0];
    for (std::size_t c = 0; c < take.size(); ++c)
      fb.insert(take[c], Imf::Slice::Make(Imf::FLOAT, m.ptr<float>(0) + c, dw, xs, ys));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    if (mode == ImageDecode::kColour8) {
      if (m.channels() == 1) cv::merge(std::vector<cv::Mat>{m, m, m}, m);
      m.convertTo(m, CV_8U, 255.0);
    }
    return m;
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw bad(path, e.what());
  }
}

// ---------------------------------------------------------------------------- JPEG

struct JpegErrors {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char text[JMSG_LENGTH_MAX];
};

void jpeg_error_to_jump(j_common_ptr c) {
  auto* e = reinterpret_cast<JpegErrors*>(c->err);
  (*c->err->format_message)(c, e->text);
  std::longjmp(e->jump, 1);
}
void jpeg_ignore_message(j_common_ptr) {}

bool jpeg_start(jpeg_decompress_struct* d, JpegErrors* e, std::FILE* f, ImageDecode mode, std::uint64_t* w,
                std::uint64_t* h, int* channels) {
  if (setjmp(e->jump)) return false;
  jpeg_stdio_src(d, f);
  jpeg_read_header(d, TRUE);
  *w = d->image_width;
  *h = d->image_height;
  if (*w == 0 || *h == 0 || *w > kMaxSide || *h > kMaxSide || *w * *h > kMaxPixels) return true;  // refused there
  if (mode == ImageDecode::kColour8 || d->num_components != 1) d->out_color_space = JCS_EXT_BGR;
  jpeg_start_decompress(d);
  *channels = d->output_components;
  return true;
}

bool jpeg_rows(jpeg_decompress_struct* d, JpegErrors* e, unsigned char* data, std::size_t step) {
  if (setjmp(e->jump)) return false;
  while (d->output_scanline < d->output_height) {
    JSAMPROW row = data + step * d->output_scanline;
    jpeg_read_scanlines(d, &row, 1);
  }
  jpeg_finish_decompress(d);
  return true;
}

cv::Mat decode_jpeg(const std::string& path, ImageDecode mode) {
  File f = open_file(path);
  jpeg_decompress_struct d;
  JpegErrors e;
  d.err = jpeg_std_error(&e.mgr);
  e.mgr.error_exit = jpeg_error_to_jump;
  e.mgr.output_message = jpeg_ignore_message;
  e.text[0] = 0;
  jpeg_create_decompress(&d);
  struct Guard {
    jpeg_decompress_struct* d;
    ~Guard() { jpeg_destroy_decompress(d); }
  } guard{&d};
  std::uint64_t w = 0, h = 0;
  int channels = 0;
  if (!jpeg_start(&d, &e, f.get(), mode, &w, &h, &channels)) throw bad(path, e.text);
  check_size(path, w, h);
  if (channels != 1 && channels != 3) throw bad(path, "a JPEG of " + std::to_string(channels) + " components");
  cv::Mat m(static_cast<int>(h), static_cast<int>(w), CV_MAKETYPE(CV_8U, channels));
  if (!jpeg_rows(&d, &e, m.data, m.step[0])) throw bad(path, std::string(e.text) + " (truncated or corrupt JPEG)");
  return m;
}

}  // namespace

cv::Mat decode_image(const std::string& path, ImageFormat format, ImageDecode mode) {
  switch (format) {
    case ImageFormat::kPng:
      return decode_png(path, mode);
    case ImageFormat::kTiff:
      return decode_tiff(path, mode);
    case ImageFormat::kExr:
      return decode_exr(path, mode);
    case ImageFormat::kJpeg:
      return decode_jpeg(path, mode);
  }
  throw bad(path, "unknown format");
}

std::vector<unsigned char> encode_png(const cv::Mat& image) {
  const int depth = image.depth(), channels = image.channels();
  if ((depth != CV_8U && depth != CV_16U) || (channels != 1 && channels != 3 && channels != 4) || image.empty())
    throw Error(ErrorKind::kOutput, "encode_png: expected an 8- or 16-bit image of 1, 3 or 4 channels");
  PngMessage msg;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &msg, png_error_to_jump, png_ignore_warning);
  if (!png) throw Error(ErrorKind::kOutput, "libpng could not start");
  png_infop info = png_create_info_struct(png);
  struct Guard {
    png_structp* p;
    png_infop* i;
    ~Guard() { png_destroy_write_struct(p, i); }
  } guard{&png, &info};
  if (!info) throw Error(ErrorKind::kOutput, "libpng could not start");
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.rows));
  for (int y = 0; y < image.rows; ++y) rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(image.ptr(y));
  const int colour = channels == 1 ? PNG_COLOR_TYPE_GRAY : channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA;
  std::vector<unsigned char> out;
  if (!png_encode(png, info, &out, static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows),
                  depth == CV_16U ? 16 : 8, colour, depth == CV_16U && little_endian(), channels >= 3, rows.data()))
    throw Error(ErrorKind::kOutput, std::string("libpng: ") + msg.text);
  return out;
}

}  // namespace graspga::detail
