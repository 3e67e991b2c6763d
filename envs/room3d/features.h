// The room3d image features: what the robot's controller sees of a rendered frame.
//
// From an RGBA frame (row 0 the top), with OpenCV:
//   red mask     HSV (OpenCV: H in [0, 180), S, V in [0, 255]) with the hue wrap:
//                (H <= red_hue_max OR H >= red_hue_min) AND S >= min_saturation AND
//                V >= min_value.
//   red_pixels   the mask's area, pixels.
//   visible      red_pixels >= min_area.
//   centroid_x   mean over the mask of (2 (c + 0.5) / width − 1), c the column: −1 at the
//                left edge, +1 at the right edge; 0 when not visible.
//   size         sqrt(red_pixels / (width · height)), in [0, 1]; 0 when not visible.
//   floor_fraction  the fraction of pixels of the floor region whose R, G and B are each
//                within floor_tolerance of floor_color. The floor region is the lower-middle
//                of the image: rows [height/2, height), columns [width/4, width − width/4)
//                (integer division). With the default camera (eye 1.5 m, vertical FOV 45°)
//                and a wall at distance d straight ahead, it is about
//                max(0, 1 − 1.5 / (d · tan 22.5°)) = max(0, 1 − 3.62 m / d): 0 within
//                3.6 m of a wall, 0.64 at 10 m.
//
// The feature vector (Extract), scaled so that each entry spans a range of order 1 and
// Euclidean distances between vectors are meaningful:
//   [ visible,                    0 or 1
//     visible · centroid_x,       [−1, 1]
//     size_scale · size,          size_scale = 2: a flag 1 m away ≈ 1.4, 10 m away ≈ 0.2
//     floor_fraction ]            [0, 1]
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "common/box.h"
#include "envs/room3d/room_geometry.h"

namespace dpw {
namespace room3d {

// The thresholds and scales of FrameFeatures. Value type.
struct FeatureParams {
  int red_hue_max = 10;   // red: H <= red_hue_max ...
  int red_hue_min = 170;  // ... or H >= red_hue_min (OpenCV hue, 0..179)
  int min_saturation = 100;
  int min_value = 60;
  int min_area = 3;         // visible iff at least this many red pixels
  double size_scale = 2.0;  // the third feature is size_scale · size
  Rgb8 floor_color = RoomGeometry{}.floor_color;
  int floor_tolerance = 8;  // per channel, 0..255
};

// The raw measurements of one frame (see the top of this file).
struct FeatureValues {
  int red_pixels = 0;
  bool visible = false;
  double centroid_x = 0.0;
  double size = 0.0;
  double floor_fraction = 0.0;
};

// Extracts features from width × height RGBA frames. Every buffer is allocated once, in
// the constructor. Not thread-safe (use one per thread); movable.
class FrameFeatures {
 public:
  static constexpr int kDim = 4;

  // Requires width, height >= 1.
  FrameFeatures(int width, int height, const FeatureParams& params = FeatureParams{});

  // Returns the raw measurements of `rgba` (width · height · 4 bytes, row 0 the top).
  FeatureValues Measure(const uint8_t* rgba);
  // Returns the feature vector of `rgba` (see the top of this file).
  Vec<kDim> Extract(const uint8_t* rgba);
  // Returns the feature vector of measurements `v`.
  Vec<kDim> ToVector(const FeatureValues& v) const;

  int width() const { return width_; }
  int height() const { return height_; }
  const FeatureParams& params() const { return params_; }
  // The floor region: columns [x0, x1), rows [y0, y1).
  int floor_x0() const { return width_ / 4; }
  int floor_x1() const { return width_ - width_ / 4; }
  int floor_y0() const { return height_ / 2; }
  int floor_y1() const { return height_; }

 private:
  int width_, height_;
  FeatureParams params_;
  cv::Mat hsv_;  // CV_8UC3
  // Per-channel rules of the red mask and of a floor pixel, as 0/1 tables.
  uint8_t hue_ok_[256], sat_ok_[256], val_ok_[256];
  uint8_t floor_r_[256], floor_g_[256], floor_b_[256];
};

}  // namespace room3d
}  // namespace dpw
