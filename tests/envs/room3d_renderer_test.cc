// room3d renderer: camera matrices, what the camera sees, image sizes, determinism.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include "envs/room3d/features.h"
#include "envs/room3d/renderer.h"
#include "envs/room3d/room_geometry.h"

// Leak suppression for libOSMesa under ASan: see envs/room3d/renderer.cc.

namespace dpw {
namespace room3d {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::unique_ptr<RoomRenderer> Make(int w, int h, const RoomGeometry& g = RoomGeometry{}) {
  auto r = RoomRenderer::Create(g, w, h);
  EXPECT_TRUE(r.ok()) << r.status().message();
  return r.ok() ? std::move(r).value() : nullptr;
}

bool IsRed(const uint8_t* p) { return p[0] > 150 && p[1] < 80 && p[2] < 80; }

bool SameRgb(const uint8_t* p, const Rgb8& c) { return p[0] == c.r && p[1] == c.g && p[2] == c.b; }

bool IsRoomColor(const uint8_t* p, const RoomGeometry& g) {
  if (SameRgb(p, g.floor_color) || SameRgb(p, g.ceiling_color)) return true;
  for (const Rgb8& w : g.wall_colors) {
    if (SameRgb(p, w)) return true;
  }
  return false;
}

struct RedStats {
  int count = 0;
  double mean_col = 0.0;
};

RedStats Red(const uint8_t* img, int w, int h) {
  RedStats s;
  double sum = 0.0;
  for (int i = 0; i < w * h; ++i) {
    if (IsRed(img + 4 * i)) {
      ++s.count;
      sum += i % w;
    }
  }
  if (s.count > 0) s.mean_col = sum / s.count;
  return s;
}

// Projects world point p to normalised device coordinates.
Eigen::Vector3d Ndc(const RoomGeometry& g, const Pose& pose, const Eigen::Vector3d& p) {
  const Eigen::Vector4d c = ProjectionMatrix(g, 4.0 / 3.0) * ViewMatrix(g, pose) *
                            Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  return c.head<3>() / c.w();
}

TEST(Room3dGeometry, StraightAheadProjectsToTheCentre) {
  const RoomGeometry g;
  const Eigen::Vector3d n = Ndc(g, {2, 5, 0}, {6, 5, g.eye_height});
  EXPECT_NEAR(n.x(), 0.0, 1e-12);
  EXPECT_NEAR(n.y(), 0.0, 1e-12);
  EXPECT_GT(n.z(), -1.0);
  EXPECT_LT(n.z(), 1.0);
}

TEST(Room3dGeometry, LeftOfTheHeadingIsNegativeNdcX) {
  const RoomGeometry g;
  // Heading +x: +y is to the left (θ counts from +x toward +y).
  EXPECT_LT(Ndc(g, {2, 5, 0}, {6, 7, g.eye_height}).x(), 0.0);
  EXPECT_GT(Ndc(g, {2, 5, 0}, {6, 3, g.eye_height}).x(), 0.0);
  // Heading +y: −x is to the left; the floor is below the centre.
  EXPECT_LT(Ndc(g, {5, 2, kPi / 2}, {3, 6, g.eye_height}).x(), 0.0);
  EXPECT_LT(Ndc(g, {5, 2, kPi / 2}, {5, 6, 0.0}).y(), 0.0);
}

TEST(Room3dGeometry, TopEdgeOfTheFieldOfView) {
  const RoomGeometry g;
  // A point 22.5° above the horizon lies on the top edge (vertical FOV 45°).
  const double d = 4.0;
  const Eigen::Vector3d n = Ndc(g, {2, 5, 0}, {2 + d, 5, g.eye_height + d * std::tan(kPi / 8)});
  EXPECT_NEAR(n.y(), 1.0, 1e-9);
}

TEST(Room3dGeometry, ValidateRejectsBadValues) {
  EXPECT_TRUE(RoomGeometry{}.Validate().ok());
  RoomGeometry g;
  g.eye_height = 0.5;
  EXPECT_FALSE(g.Validate().ok());
  g = RoomGeometry{};
  g.fov_y_deg = 0;
  EXPECT_FALSE(g.Validate().ok());
  g = RoomGeometry{};
  g.room_size = -1;
  EXPECT_FALSE(g.Validate().ok());
}

TEST(Room3dRenderer, CreateRejectsBadSizes) {
  EXPECT_FALSE(RoomRenderer::Create(RoomGeometry{}, 0, 60).ok());
  EXPECT_FALSE(RoomRenderer::Create(RoomGeometry{}, 80, -1).ok());
  EXPECT_FALSE(RoomRenderer::Create(RoomGeometry{}, kMaxImageSide + 1, 60).ok());
  RoomGeometry g;
  g.eye_height = 3.0;
  auto r = RoomRenderer::Create(g, 80, 60);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("eye_height"), std::string::npos);
}

TEST(Room3dRenderer, FlagStraightAheadIsInTheMiddle) {
  auto r = Make(80, 60);
  ASSERT_NE(r, nullptr);
  const uint8_t* img = r->Render({2, 5, 0}, {6, 5});
  // The 4×4 block at the image centre is red.
  for (int y = 28; y < 32; ++y) {
    for (int x = 38; x < 42; ++x) EXPECT_TRUE(IsRed(img + 4 * (y * 80 + x))) << x << "," << y;
  }
  const RedStats s = Red(img, 80, 60);
  EXPECT_GT(s.count, 50);
  EXPECT_NEAR(s.mean_col, 39.5, 1.0);
}

TEST(Room3dRenderer, FlagThirtyDegreesLeftIsInTheLeftHalf) {
  auto r = Make(80, 60);
  ASSERT_NE(r, nullptr);
  // Bearing +30° (toward +y) from a robot facing +x: the robot's left.
  const double d = 4.0;
  const Vec<2> flag{2 + d * std::cos(kPi / 6), 5 + d * std::sin(kPi / 6)};
  const RedStats left = Red(r->Render({2, 5, 0}, flag), 80, 60);
  EXPECT_GT(left.count, 20);
  EXPECT_LT(left.mean_col, 40.0 - 10.0);
  // Bearing −30°: the right half.
  const Vec<2> flag_r{2 + d * std::cos(kPi / 6), 5 - d * std::sin(kPi / 6)};
  const RedStats right = Red(r->Render({2, 5, 0}, flag_r), 80, 60);
  EXPECT_GT(right.count, 20);
  EXPECT_GT(right.mean_col, 40.0 + 10.0);
  // Mirror images: same pixel count, mirrored centroid.
  EXPECT_NEAR(left.count, right.count, 0.05 * left.count);
  EXPECT_NEAR(left.mean_col + right.mean_col, 79.0, 1.0);
}

TEST(Room3dRenderer, FlagBehindIsNotSeen) {
  auto r = Make(80, 60);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(Red(r->Render({6, 5, 0}, {2, 5}), 80, 60).count, 0);
  // Facing −x, the same flag is seen.
  EXPECT_GT(Red(r->Render({6, 5, kPi}, {2, 5}), 80, 60).count, 20);
}

TEST(Room3dRenderer, EveryPixelIsARoomOrFlagColour) {
  const RoomGeometry g;
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{64, 48}, {320, 240}, {17, 9}}) {
    auto r = Make(w, h);
    ASSERT_NE(r, nullptr);
    EXPECT_EQ(r->width(), w);
    EXPECT_EQ(r->height(), h);
    const uint8_t* img = r->Render({2, 5, 0.3}, {6, 5});
    // Corners: top corners are ceiling or wall, bottom corners floor or wall.
    for (int i : {0, w - 1, (h - 1) * w, h * w - 1}) {
      EXPECT_TRUE(IsRoomColor(img + 4 * i, g)) << w << "x" << h << " pixel " << i;
    }
    EXPECT_TRUE(SameRgb(img + 4 * ((h - 1) * w + w / 2), g.floor_color));
    EXPECT_TRUE(SameRgb(img + 4 * (w / 2), g.ceiling_color));
    int other = 0;
    for (int i = 0; i < w * h; ++i) {
      const uint8_t* p = img + 4 * i;
      if (!IsRoomColor(p, g) && !SameRgb(p, g.flag_color)) ++other;
      EXPECT_EQ(p[3], 255);
    }
    EXPECT_EQ(other, 0) << w << "x" << h;
  }
}

TEST(Room3dRenderer, TopRowIsCeilingAndBottomRowIsFloor) {
  const RoomGeometry g;
  auto r = Make(80, 60);
  ASSERT_NE(r, nullptr);
  // Robot in the middle facing a far wall: top row ceiling, bottom row floor (row 0 = top).
  const uint8_t* img = r->Render({5, 5, 0}, {9, 9});
  for (int x = 0; x < 80; ++x) {
    EXPECT_TRUE(SameRgb(img + 4 * x, g.ceiling_color)) << x;
    EXPECT_TRUE(SameRgb(img + 4 * (59 * 80 + x), g.floor_color)) << x;
  }
  // The wall at x = 10 fills the centre row.
  EXPECT_TRUE(SameRgb(img + 4 * (30 * 80 + 40), g.wall_colors[1]));
}

TEST(Room3dRenderer, RendersAreBitIdentical) {
  auto r = Make(80, 60);
  ASSERT_NE(r, nullptr);
  const size_t n = 80 * 60 * 4;
  const Pose a{3.1, 4.2, 0.7}, b{7.5, 2.0, 2.9};
  const Vec<2> fa{6.0, 7.0}, fb{2.0, 3.0};
  const uint8_t* p = r->Render(a, fa);
  const std::vector<uint8_t> first(p, p + n);
  EXPECT_EQ(std::memcmp(first.data(), r->Render(a, fa), n), 0);
  p = r->Render(b, fb);
  const std::vector<uint8_t> other(p, p + n);
  EXPECT_NE(std::memcmp(first.data(), other.data(), n), 0);
  EXPECT_EQ(std::memcmp(first.data(), r->Render(a, fa), n), 0);
  // A second renderer on the same thread gives the same frame, and switching back works.
  auto r2 = Make(80, 60);
  ASSERT_NE(r2, nullptr);
  EXPECT_EQ(std::memcmp(first.data(), r2->Render(a, fa), n), 0);
  EXPECT_EQ(std::memcmp(other.data(), r->Render(b, fb), n), 0);
}

TEST(Room3dRenderer, OneRendererPerThreadGivesTheSameFrames) {
  const Pose poses[3] = {{3.1, 4.2, 0.7}, {7.5, 2.0, 2.9}, {5.0, 5.0, -1.0}};
  const Vec<2> flags[3] = {{6.0, 7.0}, {2.0, 3.0}, {7.0, 1.0}};
  const size_t n = 160 * 120 * 4;
  std::vector<std::vector<uint8_t>> reference;
  {
    auto r = Make(160, 120);
    ASSERT_NE(r, nullptr);
    for (int i = 0; i < 3; ++i) {
      const uint8_t* p = r->Render(poses[i], flags[i]);
      reference.emplace_back(p, p + n);
    }
  }
  int mismatches[2] = {0, 0};
  bool created[2] = {false, false};
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t) {
    threads.emplace_back([&, t] {
      auto r = RoomRenderer::Create(RoomGeometry{}, 160, 120);
      if (!r.ok()) return;
      created[t] = true;
      for (int k = 0; k < 20; ++k) {
        const int i = (k + t) % 3;
        if (std::memcmp(reference[i].data(), (*r)->Render(poses[i], flags[i]), n) != 0) {
          ++mismatches[t];
        }
      }
    });
  }
  for (std::thread& th : threads) th.join();
  for (int t = 0; t < 2; ++t) {
    EXPECT_TRUE(created[t]) << t;
    EXPECT_EQ(mismatches[t], 0) << t;
  }
}

TEST(Room3dRenderer, RenderedFramesGiveTheExpectedFeatures) {
  auto r = Make(80, 60);
  ASSERT_NE(r, nullptr);
  FrameFeatures ff(80, 60);
  // Flag 4 m straight ahead: visible, centred.
  const FeatureValues ahead = ff.Measure(r->Render({2, 5, 0}, {6, 5}));
  EXPECT_TRUE(ahead.visible);
  EXPECT_NEAR(ahead.centroid_x, 0.0, 0.02);
  EXPECT_GT(ahead.size, 0.15);
  EXPECT_LT(ahead.size, 0.4);
  // Nearer is bigger.
  EXPECT_GT(ff.Measure(r->Render({4, 5, 0}, {6, 5})).size, ahead.size);
  // Flag behind, wall straight ahead at distance d: floor cue ≈ 1 − 1.5 / (d tan 22.5°).
  for (double d : {3.0, 5.0, 8.0}) {
    const FeatureValues v = ff.Measure(r->Render({10 - d, 5, 0}, {0.5, 5}));
    EXPECT_FALSE(v.visible);
    const double expected = std::max(0.0, 1.0 - 1.5 / (d * std::tan(kPi / 8)));
    EXPECT_NEAR(v.floor_fraction, expected, 0.05) << d;
  }
}

}  // namespace
}  // namespace room3d
}  // namespace dpw
