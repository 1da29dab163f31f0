// Segmentation overlay drawing (OpenCV stays here).
#include <stdexcept>
#include <algorithm>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "graspga/core/error.hpp"
#include "graspga/perception/input.hpp"

namespace graspga {

RgbImage draw_label_overlay(const LoadedInput& input, const std::vector<std::uint16_t>& labels, int target_id) {
  const Cloud& c = input.cloud;
  if (!c.organized()) throw std::invalid_argument("draw_label_overlay needs an organized input");
  const int W = c.width, H = c.height;
  cv::Mat img(H, W, CV_8UC3);
  if (!input.rgb.empty()) {
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * W + u;
        const Rgb8& p = input.rgb.pixels[i];
        // Pixels without depth are dimmed: what the planner never saw is visible as such.
        const int k = is_finite(c.points[i]) ? 1 : 3;
        img.at<cv::Vec3b>(v, u) = cv::Vec3b(p[0] / k, p[1] / k, p[2] / k);
      }
  } else {  // grey depth: near bright, far dark, invalid black
    float zmin = 1e9f, zmax = 0;
    for (const auto& p : c.points)
      if (is_finite(p)) {
        zmin = std::min(zmin, p.z());
        zmax = std::max(zmax, p.z());
      }
    const float span = std::max(1e-3f, zmax - zmin);
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const auto& p = c.points[static_cast<std::size_t>(v) * W + u];
        const std::uint8_t g = is_finite(p) ? static_cast<std::uint8_t>(60 + 180 * (zmax - p.z()) / span) : 0;
        img.at<cv::Vec3b>(v, u) = cv::Vec3b(g, g, g);
      }
  }
  static const cv::Vec3b palette[] = {{230, 60, 60},  {60, 200, 60},  {240, 200, 40}, {200, 60, 220},
                                      {40, 220, 220}, {250, 130, 30}, {140, 90, 250}, {250, 250, 250}};
  int max_label = 0;
  for (auto l : labels) max_label = std::max<int>(max_label, l);
  std::vector<cv::Rect> boxes(static_cast<std::size_t>(max_label + 1));
  std::vector<bool> seen(boxes.size(), false);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const std::uint16_t l = labels[static_cast<std::size_t>(v) * W + u];
      if (l == 0) continue;
      const cv::Vec3b tint = l == 1 ? cv::Vec3b(40, 90, 230) : palette[(l - 2) % 8];
      cv::Vec3b& px = img.at<cv::Vec3b>(v, u);
      const float a = l == 1 ? 0.35f : 0.55f;
      for (int k = 0; k < 3; ++k) px[k] = static_cast<std::uint8_t>((1 - a) * px[k] + a * tint[k]);
      if (l >= 2) {
        cv::Rect r(u, v, 1, 1);
        boxes[l] = seen[l] ? (boxes[l] | r) : r;
        seen[l] = true;
      }
    }
  // Each label above its box's corner, inside the image, and moved down past the labels
  // already placed that it would cover (boxes that share a corner: a small object beside a
  // large one's top edge).
  std::vector<cv::Rect> placed;
  for (int l = 2; l <= max_label; ++l) {
    if (!seen[static_cast<std::size_t>(l)]) continue;
    const bool target = l - 2 == target_id;
    const cv::Vec3b col = palette[(l - 2) % 8];
    cv::rectangle(img, boxes[l], target ? cv::Scalar(255, 255, 255) : cv::Scalar(col[0], col[1], col[2]),
                  target ? 2 : 1);
    const std::string text = "object " + std::to_string(l - 2) + (target ? " (target)" : "");
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &baseline);
    cv::Rect r(std::clamp(boxes[l].x, 0, std::max(0, W - size.width - 2)), std::max(0, boxes[l].y - 4 - size.height),
               size.width, size.height + baseline);
    for (bool moved = true; moved && r.y + r.height < H;) {
      moved = false;
      for (const auto& q : placed)
        if ((r & q).area() > 0) {
          r.y = q.y + q.height + 1;
          moved = true;
        }
    }
    placed.push_back(r);
    cv::putText(img, text, cv::Point(r.x, r.y + size.height), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255),
                1, cv::LINE_AA);
  }
  RgbImage out;
  out.width = W;
  out.height = H;
  out.pixels.resize(static_cast<std::size_t>(W) * H);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
      out.pixels[static_cast<std::size_t>(v) * W + u] = {p[0], p[1], p[2]};
    }
  return out;
}

}  // namespace graspga
