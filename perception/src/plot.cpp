#include "graspga/perception/plot.hpp"

#include <algorithm>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "graspga/core/atomic_file.hpp"
#include "graspga/core/error.hpp"
#include "image_write.hpp"

namespace graspga {

void save_line_plot(const std::string& path, const std::string& title, const std::string& xlabel,
                    const std::string& ylabel, const std::vector<PlotSeries>& series, double ymax) {
  const int W = 900, H = 560, L = 80, R = 20, T = 40, B = 60;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  double xmax = 0, ylargest = 0, ysmallest = 0;
  for (const auto& s : series) {
    for (double v : s.x) xmax = std::max(xmax, v);
    for (double v : s.y) {
      ylargest = std::max(ylargest, v);
      ysmallest = std::min(ysmallest, v);
    }
  }
  if (ymax <= 0) ymax = ylargest > 0 ? ylargest * 1.05 : 1.0;
  // Below 0 when the data go there (a fitness with a reward subtracted), at most as far down
  // as the axis goes up.
  const double ymin = std::max(-ymax, 1.05 * ysmallest);
  if (xmax <= 0) xmax = 1;
  auto px = [&](double x) { return L + static_cast<int>((W - L - R) * x / xmax); };
  auto py = [&](double y) {
    return H - B - static_cast<int>((H - T - B) * (std::clamp(y, ymin, ymax) - ymin) / (ymax - ymin));
  };
  cv::rectangle(img, {L, T}, {W - R, H - B}, cv::Scalar(0, 0, 0), 1);
  for (int k = 0; k <= 5; ++k) {
    const double y = ymin + (ymax - ymin) * k / 5, x = xmax * k / 5;
    cv::line(img, {L, py(y)}, {W - R, py(y)}, cv::Scalar(225, 225, 225), 1);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", y);
    cv::putText(img, buf, {8, py(y) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    std::snprintf(buf, sizeof buf, "%.3g", x);
    cv::putText(img, buf, {px(x) - 20, H - B + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  for (std::size_t s = 0; s < series.size(); ++s) {
    const auto& ser = series[s];
    const cv::Scalar c(ser.colour[2], ser.colour[1], ser.colour[0]);
    for (std::size_t i = 1; i < ser.x.size() && i < ser.y.size(); ++i)
      cv::line(img, {px(ser.x[i - 1]), py(ser.y[i - 1])}, {px(ser.x[i]), py(ser.y[i])}, c, 2, cv::LINE_AA);
    const int yl = T + 20 + 22 * static_cast<int>(s);
    cv::line(img, {W - 300, yl}, {W - 270, yl}, c, 3);
    cv::putText(img, ser.label, {W - 262, yl + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::putText(img, title, {L, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, xlabel, {W / 2 - 60, H - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, ylabel, {8, T - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  detail::write_image(path, img, "plot");
}

std::size_t draw_points(RgbImage& image, const CameraIntrinsics& K, const std::vector<Eigen::Vector3f>& pts,
                        const Rgb8& colour, int radius) {
  std::vector<std::size_t> order(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return pts[a].z() > pts[b].z(); });
  std::vector<bool> hit(image.pixels.size(), false);
  std::size_t count = 0;
  for (std::size_t i : order) {
    const auto uv = project(K, pts[i]);
    if (!uv) continue;
    // Nearer points a touch brighter: the hand's shape reads in the overlay.
    const float shade = std::clamp(1.25f - 0.5f * pts[i].z(), 0.6f, 1.0f);
    const Rgb8 c{static_cast<std::uint8_t>(colour[0] * shade), static_cast<std::uint8_t>(colour[1] * shade),
                 static_cast<std::uint8_t>(colour[2] * shade)};
    const int u0 = static_cast<int>(std::lround(uv->x())), v0 = static_cast<int>(std::lround(uv->y()));
    for (int dv = -radius; dv <= radius; ++dv)
      for (int du = -radius; du <= radius; ++du) {
        if (du * du + dv * dv > radius * radius) continue;
        const int u = u0 + du, v = v0 + dv;
        if (u < 0 || v < 0 || u >= image.width || v >= image.height) continue;
        const std::size_t k = static_cast<std::size_t>(v) * image.width + u;
        image.pixels[k] = c;
        if (!hit[k]) {
          hit[k] = true;
          ++count;
        }
      }
  }
  return count;
}

}  // namespace graspga
