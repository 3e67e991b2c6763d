// room3d features on synthetic frames: visibility, centroid, size, hue wrap, floor cue.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "envs/room3d/features.h"
#include "envs/room3d/room_geometry.h"

namespace dpw {
namespace room3d {
namespace {

constexpr int kW = 80, kH = 60;

// An RGBA frame filled with colour c.
struct Frame {
  int w, h;
  std::vector<uint8_t> px;
  Frame(int w_, int h_, Rgb8 c) : w(w_), h(h_), px(static_cast<size_t>(w_) * h_ * 4) {
    Fill(0, 0, w, h, c);
  }
  // Paints columns [x0, x1), rows [y0, y1) with c.
  void Fill(int x0, int y0, int x1, int y1, Rgb8 c) {
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        uint8_t* p = &px[4 * (static_cast<size_t>(y) * w + x)];
        p[0] = c.r;
        p[1] = c.g;
        p[2] = c.b;
        p[3] = 255;
      }
    }
  }
  const uint8_t* data() const { return px.data(); }
};

const RoomGeometry kG;

// A plausible room view: ceiling on top, a wall in the middle, floor below.
Frame RoomView() {
  Frame f(kW, kH, kG.wall_colors[1]);
  f.Fill(0, 0, kW, 15, kG.ceiling_color);
  f.Fill(0, 45, kW, kH, kG.floor_color);
  return f;
}

TEST(Room3dFeatures, RoomColoursAreNotRed) {
  FrameFeatures ff(kW, kH);
  for (Rgb8 c : {kG.floor_color, kG.ceiling_color, kG.wall_colors[0], kG.wall_colors[1],
                 kG.wall_colors[2], kG.wall_colors[3]}) {
    const Frame f(kW, kH, c);
    const FeatureValues v = ff.Measure(f.data());
    EXPECT_EQ(v.red_pixels, 0);
    EXPECT_FALSE(v.visible);
    EXPECT_EQ(v.size, 0.0);
  }
  const Frame flag(kW, kH, kG.flag_color);
  EXPECT_EQ(ff.Measure(flag.data()).red_pixels, kW * kH);
}

TEST(Room3dFeatures, EmptyRoomIsNotVisible) {
  FrameFeatures ff(kW, kH);
  const Frame f = RoomView();
  const FeatureValues v = ff.Measure(f.data());
  EXPECT_FALSE(v.visible);
  EXPECT_EQ(v.red_pixels, 0);
  EXPECT_EQ(v.size, 0.0);
  EXPECT_EQ(v.centroid_x, 0.0);
  const Vec<4> x = ff.Extract(f.data());
  EXPECT_EQ(x[0], 0.0);
  EXPECT_EQ(x[1], 0.0);
  EXPECT_EQ(x[2], 0.0);
  // Floor region rows [30, 60): rows 45..59 are floor, half of it.
  EXPECT_DOUBLE_EQ(x[3], 0.5);
}

TEST(Room3dFeatures, RedRectangleCentroidAndSize) {
  FrameFeatures ff(kW, kH);
  Frame f = RoomView();
  // Columns [10, 20), rows [20, 40): 200 pixels, mean column 14.5.
  f.Fill(10, 20, 20, 40, kG.flag_color);
  const FeatureValues v = ff.Measure(f.data());
  EXPECT_TRUE(v.visible);
  EXPECT_EQ(v.red_pixels, 200);
  EXPECT_NEAR(v.centroid_x, 2.0 * 15.0 / kW - 1.0, 1e-12);  // −0.625
  EXPECT_NEAR(v.size, std::sqrt(200.0 / (kW * kH)), 1e-12);
  const Vec<4> x = ff.Extract(f.data());
  EXPECT_EQ(x[0], 1.0);
  EXPECT_NEAR(x[1], -0.625, 1e-12);
  EXPECT_NEAR(x[2], 2.0 * std::sqrt(200.0 / (kW * kH)), 1e-12);
  // The rectangle lies outside the floor region: the floor cue is unchanged.
  EXPECT_DOUBLE_EQ(x[3], 0.5);
}

TEST(Room3dFeatures, CentroidEdgesAreMinusOneAndOne) {
  FrameFeatures ff(kW, kH);
  Frame left = RoomView();
  left.Fill(0, 0, 1, kH, kG.flag_color);
  EXPECT_NEAR(ff.Measure(left.data()).centroid_x, -1.0 + 1.0 / kW, 1e-12);
  Frame right = RoomView();
  right.Fill(kW - 1, 0, kW, kH, kG.flag_color);
  EXPECT_NEAR(ff.Measure(right.data()).centroid_x, 1.0 - 1.0 / kW, 1e-12);
  const Frame all(kW, kH, kG.flag_color);
  const FeatureValues v = ff.Measure(all.data());
  EXPECT_NEAR(v.centroid_x, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(v.size, 1.0);
}

TEST(Room3dFeatures, MinAreaDecidesVisibility) {
  FrameFeatures ff(kW, kH);  // min_area 3
  Frame f = RoomView();
  f.Fill(40, 20, 42, 21, kG.flag_color);  // 2 pixels
  EXPECT_FALSE(ff.Measure(f.data()).visible);
  EXPECT_EQ(ff.Measure(f.data()).red_pixels, 2);
  EXPECT_EQ(ff.Measure(f.data()).size, 0.0);
  f.Fill(40, 20, 43, 21, kG.flag_color);  // 3 pixels
  EXPECT_TRUE(ff.Measure(f.data()).visible);
  FeatureParams p;
  p.min_area = 4;
  FrameFeatures ff4(kW, kH, p);
  EXPECT_FALSE(ff4.Measure(f.data()).visible);
}

TEST(Room3dFeatures, RedAcrossTheHueWrap) {
  FrameFeatures ff(kW, kH);
  // OpenCV hue (0..180) of (255, 25, 0) is about 3; of (255, 0, 25) about 177.
  Frame lo = RoomView();
  lo.Fill(0, 0, 10, 10, {255, 25, 0});
  EXPECT_EQ(ff.Measure(lo.data()).red_pixels, 100);
  Frame hi = RoomView();
  hi.Fill(0, 0, 10, 10, {255, 0, 25});
  EXPECT_EQ(ff.Measure(hi.data()).red_pixels, 100);
  Frame both = RoomView();
  both.Fill(0, 0, 10, 10, {255, 25, 0});
  both.Fill(70, 0, 80, 10, {255, 0, 25});
  const FeatureValues v = ff.Measure(both.data());
  EXPECT_EQ(v.red_pixels, 200);
  EXPECT_NEAR(v.centroid_x, 0.0, 1e-12);
  // Not red: orange (hue ~15), magenta (hue ~150), dark red (value too low), pink
  // (saturation too low).
  for (Rgb8 c : {Rgb8{255, 128, 0}, Rgb8{255, 0, 255}, Rgb8{40, 0, 0}, Rgb8{255, 180, 180}}) {
    Frame f = RoomView();
    f.Fill(0, 0, 10, 10, c);
    EXPECT_EQ(ff.Measure(f.data()).red_pixels, 0) << int(c.r) << "," << int(c.g) << "," << int(c.b);
  }
}

TEST(Room3dFeatures, FloorCueIsOneForFloorAndZeroForWall) {
  FrameFeatures ff(kW, kH);
  EXPECT_EQ(ff.floor_x0(), 20);
  EXPECT_EQ(ff.floor_x1(), 60);
  EXPECT_EQ(ff.floor_y0(), 30);
  EXPECT_EQ(ff.floor_y1(), 60);
  // All floor in the lower-middle region (the rest wall): 1.
  Frame f(kW, kH, kG.wall_colors[0]);
  f.Fill(20, 30, 60, 60, kG.floor_color);
  EXPECT_DOUBLE_EQ(ff.Measure(f.data()).floor_fraction, 1.0);
  // All wall: 0, whatever the wall.
  for (const Rgb8& w : kG.wall_colors) {
    const Frame wall(kW, kH, w);
    EXPECT_DOUBLE_EQ(ff.Measure(wall.data()).floor_fraction, 0.0);
  }
  // Floor only outside the region: 0.
  Frame outside(kW, kH, kG.wall_colors[2]);
  outside.Fill(0, 0, kW, 30, kG.floor_color);
  outside.Fill(0, 30, 20, 60, kG.floor_color);
  outside.Fill(60, 30, 80, 60, kG.floor_color);
  EXPECT_DOUBLE_EQ(ff.Measure(outside.data()).floor_fraction, 0.0);
  // A quarter of the region: 0.25.
  Frame quarter(kW, kH, kG.wall_colors[3]);
  quarter.Fill(20, 30, 40, 45, kG.floor_color);
  EXPECT_DOUBLE_EQ(ff.Measure(quarter.data()).floor_fraction, 0.25);
}

TEST(Room3dFeatures, OddSizesAndRepeatedCallsAgree) {
  FrameFeatures ff(17, 9);
  Frame f(17, 9, kG.floor_color);
  f.Fill(0, 0, 3, 3, kG.flag_color);
  const Vec<4> a = ff.Extract(f.data());
  const Vec<4> b = ff.Extract(f.data());
  EXPECT_EQ(a, b);
  EXPECT_EQ(a[0], 1.0);
  // Region columns [4, 13), rows [4, 9): all floor.
  EXPECT_DOUBLE_EQ(a[3], 1.0);
  FrameFeatures one(1, 1);
  const Frame px(1, 1, kG.flag_color);
  EXPECT_FALSE(one.Measure(px.data()).visible);  // 1 pixel < min_area
  EXPECT_EQ(one.Measure(px.data()).red_pixels, 1);
}

}  // namespace
}  // namespace room3d
}  // namespace dpw
