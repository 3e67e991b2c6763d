// room3d trajectory pictures: the composed frame, the video and the film strip, read back.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "envs/room3d/room3d.h"
#include "envs/room3d/trajectory_media.h"

namespace dpw {
namespace room3d {
namespace {

namespace fs = std::filesystem;

// A recorded episode of `steps` straight moves toward a flag 3 m ahead.
Trajectory Record(int steps) {
  Room3dConfig c;
  auto made = Room3d::Create(c);
  EXPECT_TRUE(made.ok()) << made.status().message();
  Room3d env = std::move(made).value();
  Placement p;
  p.robot = {2.0, 5.0, 0.0};
  p.flag = {5.0, 5.0};
  Trajectory t;
  t.config = c;
  t.flag = p.flag;
  auto add = [&](int64_t step, double reward) {
    TrajectoryFrame f;
    f.rgba.assign(env.frame(), env.frame() + c.width * c.height * 4);
    f.pose = env.pose();
    f.step = step;
    f.reward = reward;
    f.visible = env.features().visible;
    t.frames.push_back(std::move(f));
  };
  env.ResetTo(p);
  add(0, 0.0);
  Rng rng(1);
  Room3d::Obs o;
  for (int s = 1; s <= steps; ++s) add(s, env.Step({0.0, 0.2}, rng, &o).reward);
  return t;
}

class Room3dMedia : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dpw_media_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST(StripFrames, AllWhenTheyFitElseEvenlySpacedWithBothEnds) {
  EXPECT_EQ(StripFrames(5, 10), (std::vector<size_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(StripFrames(101, 5), (std::vector<size_t>{0, 25, 50, 75, 100}));
  EXPECT_EQ(StripFrames(7, 1), (std::vector<size_t>{6}));
  EXPECT_TRUE(StripFrames(0, 4).empty());
  const auto s = StripFrames(101, 36);
  EXPECT_EQ(s.size(), 36u);
  EXPECT_EQ(s.front(), 0u);
  EXPECT_EQ(s.back(), 100u);
}

TEST_F(Room3dMedia, ComposedFrameIsTheViewBesideTheMap) {
  const Trajectory t = Record(3);
  const cv::Mat f = ComposeFrame(t, 2, 2);
  EXPECT_EQ(f.type(), CV_8UC3);
  EXPECT_EQ(f.cols, 160 + 120);  // the view at ×2 and a square map as tall
  EXPECT_GT(f.rows, 120);        // and a caption below
  // The view's centre is the flag's red (BGR), magnified.
  const cv::Vec3b centre = f.at<cv::Vec3b>(60, 80);
  EXPECT_GT(centre[2], 150);
  EXPECT_LT(centre[1], 80);
  // The map shows the flag in red near its middle (flag at (5, 5) in a 10 m room).
  int red = 0;
  for (int y = 40; y < 80; ++y)
    for (int x = 160 + 40; x < 160 + 80; ++x) {
      const cv::Vec3b px = f.at<cv::Vec3b>(y, x);
      red += px[2] > 150 && px[1] < 80 && px[0] < 80;
    }
  EXPECT_GT(red, 0);
}

TEST_F(Room3dMedia, VideoHasOneFramePerStepPlusTheHold) {
  const Trajectory t = Record(6);
  const std::string path = (dir_ / "ep.avi").string();
  ASSERT_TRUE(WriteVideo(t, path, 4.0, 2).ok());
  for (const auto& e : fs::directory_iterator(dir_))  // no temporary file left
    EXPECT_EQ(e.path().filename().string().find("partial"), std::string::npos) << e.path();
  cv::VideoCapture in(path);
  ASSERT_TRUE(in.isOpened());
  int frames = 0;
  cv::Mat f;
  while (in.read(f)) {
    EXPECT_EQ(f.cols, 280);
    ++frames;
  }
  EXPECT_EQ(frames, 7 + 4);  // start + 6 steps, the last held for a second at 4 fps
}

TEST_F(Room3dMedia, FilmStripTilesInRows) {
  const Trajectory t = Record(9);  // 10 frames
  const std::string path = (dir_ / "strip.png").string();
  ASSERT_TRUE(WriteFilmStrip(t, path, 1, 4, 36).ok());
  const cv::Mat strip = cv::imread(path);
  ASSERT_FALSE(strip.empty());
  const cv::Mat tile = ComposeFrame(t, 0, 1);
  const int gap = 6;
  EXPECT_EQ(strip.cols, 4 * (tile.cols + gap) + gap);
  EXPECT_EQ(strip.rows, 3 * (tile.rows + gap) + gap);  // 10 tiles, 4 per row
}

TEST_F(Room3dMedia, UnwritablePathsAreErrorsNamingTheFile) {
  const Trajectory t = Record(2);
  const Status v = WriteVideo(t, "/nonexistent/dir/ep.avi", 4.0, 1);
  EXPECT_FALSE(v.ok());
  EXPECT_NE(v.message().find("/nonexistent/dir/ep.avi"), std::string::npos);
  const Status s = WriteFilmStrip(t, "/nonexistent/dir/ep.png", 1, 4, 10);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/nonexistent/dir/ep.png"), std::string::npos);
}

}  // namespace
}  // namespace room3d
}  // namespace dpw
