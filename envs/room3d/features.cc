#include "envs/room3d/features.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <opencv2/imgproc.hpp>

namespace dpw {
namespace room3d {

FrameFeatures::FrameFeatures(int width, int height, const FeatureParams& params)
    : width_(width), height_(height), params_(params) {
  assert(width >= 1 && height >= 1);
  hsv_.create(height_, width_, CV_8UC3);
  // The mask's per-channel rules as tables: red iff hue_ok[H] & sat_ok[S] & val_ok[V].
  for (int i = 0; i < 256; ++i) {
    hue_ok_[i] = (i <= params_.red_hue_max || i >= params_.red_hue_min) ? 1 : 0;
    sat_ok_[i] = i >= params_.min_saturation ? 1 : 0;
    val_ok_[i] = i >= params_.min_value ? 1 : 0;
    const int t = params_.floor_tolerance;
    const Rgb8& f = params_.floor_color;
    floor_r_[i] = std::abs(i - f.r) <= t ? 1 : 0;
    floor_g_[i] = std::abs(i - f.g) <= t ? 1 : 0;
    floor_b_[i] = std::abs(i - f.b) <= t ? 1 : 0;
  }
}

FeatureValues FrameFeatures::Measure(const uint8_t* rgba) {
  // A header over the caller's buffer: no copy, no allocation.
  const cv::Mat frame(height_, width_, CV_8UC4, const_cast<uint8_t*>(rgba));
  cv::cvtColor(frame, hsv_, cv::COLOR_RGB2HSV);  // 4-channel input: alpha ignored

  // The red mask, its area and column sum in one pass over the HSV image.
  FeatureValues out;
  int64_t area = 0, sum_col = 0;
  for (int r = 0; r < height_; ++r) {
    const uint8_t* px = hsv_.ptr<uint8_t>(r);
    for (int c = 0; c < width_; ++c, px += 3) {
      const int m = hue_ok_[px[0]] & sat_ok_[px[1]] & val_ok_[px[2]];
      area += m;
      sum_col += m * c;
    }
  }
  out.red_pixels = static_cast<int>(area);
  out.visible = area >= params_.min_area && area > 0;
  if (out.visible) {
    const double mean_col = static_cast<double>(sum_col) / static_cast<double>(area);
    out.centroid_x = 2.0 * (mean_col + 0.5) / width_ - 1.0;
    out.size = std::sqrt(static_cast<double>(area) / (static_cast<double>(width_) * height_));
  }

  // Floor pixels of the lower-middle region, straight from the RGBA frame.
  int64_t floor = 0;
  for (int r = floor_y0(); r < floor_y1(); ++r) {
    const uint8_t* px = rgba + (static_cast<size_t>(r) * width_ + floor_x0()) * 4;
    for (int c = floor_x0(); c < floor_x1(); ++c, px += 4) {
      floor += floor_r_[px[0]] & floor_g_[px[1]] & floor_b_[px[2]];
    }
  }
  const double region_area =
      static_cast<double>(floor_y1() - floor_y0()) * static_cast<double>(floor_x1() - floor_x0());
  out.floor_fraction = region_area > 0 ? static_cast<double>(floor) / region_area : 0.0;
  return out;
}

Vec<FrameFeatures::kDim> FrameFeatures::ToVector(const FeatureValues& v) const {
  const double vis = v.visible ? 1.0 : 0.0;
  return {vis, vis * v.centroid_x, params_.size_scale * v.size, v.floor_fraction};
}

Vec<FrameFeatures::kDim> FrameFeatures::Extract(const uint8_t* rgba) {
  return ToVector(Measure(rgba));
}

}  // namespace room3d
}  // namespace dpw
