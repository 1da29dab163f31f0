#include "graspga/core/image.hpp"

#include <algorithm>

namespace graspga {

RgbImage side_by_side(const RgbImage& a, const RgbImage& b) {
  RgbImage out;
  out.width = a.width + b.width;
  out.height = a.height;
  out.pixels.assign(static_cast<std::size_t>(out.width) * out.height, Rgb8{0, 0, 0});
  for (int v = 0; v < out.height; ++v) {
    const auto row = static_cast<std::size_t>(v);
    std::copy_n(a.pixels.begin() + static_cast<std::ptrdiff_t>(row * a.width), a.width,
                out.pixels.begin() + static_cast<std::ptrdiff_t>(row * out.width));
    if (v < b.height)
      std::copy_n(b.pixels.begin() + static_cast<std::ptrdiff_t>(row * b.width), b.width,
                  out.pixels.begin() + static_cast<std::ptrdiff_t>(row * out.width + a.width));
  }
  return out;
}

}  // namespace graspga
