#include "envs/room3d/features.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace dpw {
namespace room3d {

FrameFeatures::FrameFeatures(int width, int height, const FeatureParams& params)
    : width_(width), height_(height), params_(params) {
  assert(width >= 1 && height >= 1);
  hsv_.create(height_, width_, CV_8UC3);
  mask_lo_.create(height_, width_, CV_8UC1);
  mask_hi_.create(height_, width_, CV_8UC1);
  floor_mask_.create(floor_y1() - floor_y0(), floor_x1() - floor_x0(), CV_8UC1);
}

FeatureValues FrameFeatures::Measure(const uint8_t* rgba) {
  // A header over the caller's buffer: no copy, no allocation.
  const cv::Mat frame(height_, width_, CV_8UC4, const_cast<uint8_t*>(rgba));
  cv::cvtColor(frame, hsv_, cv::COLOR_RGB2HSV);  // 4-channel input: alpha ignored
  const double s = params_.min_saturation, v = params_.min_value;
  cv::inRange(hsv_, cv::Scalar(0, s, v), cv::Scalar(params_.red_hue_max, 255, 255), mask_lo_);
  cv::inRange(hsv_, cv::Scalar(params_.red_hue_min, s, v), cv::Scalar(255, 255, 255), mask_hi_);
  cv::bitwise_or(mask_lo_, mask_hi_, mask_lo_);

  FeatureValues out;
  int64_t area = 0, sum_col = 0;
  for (int r = 0; r < height_; ++r) {
    const uint8_t* row = mask_lo_.ptr<uint8_t>(r);
    for (int c = 0; c < width_; ++c) {
      if (row[c] != 0) {
        ++area;
        sum_col += c;
      }
    }
  }
  out.red_pixels = static_cast<int>(area);
  out.visible = area >= params_.min_area && area > 0;
  if (out.visible) {
    const double mean_col = static_cast<double>(sum_col) / static_cast<double>(area);
    out.centroid_x = 2.0 * (mean_col + 0.5) / width_ - 1.0;
    out.size = std::sqrt(static_cast<double>(area) / (static_cast<double>(width_) * height_));
  }

  const cv::Mat region =
      frame(cv::Range(floor_y0(), floor_y1()), cv::Range(floor_x0(), floor_x1()));
  const int t = params_.floor_tolerance;
  const Rgb8& f = params_.floor_color;
  cv::inRange(region, cv::Scalar(f.r - t, f.g - t, f.b - t, 0),
              cv::Scalar(f.r + t, f.g + t, f.b + t, 255), floor_mask_);
  const double region_area = static_cast<double>(floor_mask_.total());
  out.floor_fraction = region_area > 0 ? cv::countNonZero(floor_mask_) / region_area : 0.0;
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
