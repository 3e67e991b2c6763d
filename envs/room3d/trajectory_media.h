// Pictures of one room3d episode: each step's camera view beside a top-down map of the
// room (walls, flag, the path so far, the robot and its heading), written as a video
// (OpenCV VideoWriter, Motion-JPEG in AVI) and as a PNG film strip.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "common/box.h"
#include "common/status.h"
#include "envs/room3d/pose.h"
#include "envs/room3d/room3d_config.h"

namespace dpw {
namespace room3d {

// One recorded moment: the view after the reset (step 0) or after step `step`. Value type.
struct TrajectoryFrame {
  std::vector<uint8_t> rgba;  // width × height RGBA, row 0 the top
  Pose pose;
  int64_t step = 0;
  double reward = 0.0;   // of this step (0 at the reset)
  double total = 0.0;    // return so far
  bool visible = false;  // the flag is seen in this view
};

// A whole recorded episode. Value type.
struct Trajectory {
  Room3dConfig config;
  Vec<2> flag{};
  std::vector<TrajectoryFrame> frames;  // frames[0] is the start
  bool reached_flag = false;
};

// Returns frame i of `t` as a BGR image: the view scaled by `scale` (nearest pixel) on the
// left, the map (as tall as the view) on the right, a caption line below.
cv::Mat ComposeFrame(const Trajectory& t, size_t i, int scale);

// Writes every frame of `t` (ComposeFrame at `scale`) to `path` as Motion-JPEG AVI at
// `fps`, or returns an error naming the file (no codec, cannot write). The file is written
// to a temporary name beside `path` and renamed when complete.
Status WriteVideo(const Trajectory& t, const std::string& path, double fps, int scale);

// Returns the indices of the frames a film strip of at most `max_tiles` shows: all of them
// if they fit, else evenly spaced ones including the first and the last.
std::vector<size_t> StripFrames(size_t frames, size_t max_tiles);

// Writes a film strip of `t` to `path` (PNG): the StripFrames tiles in reading order,
// `columns` per row, each ComposeFrame at `scale`. Returns an error naming the file on
// failure; the file is written to a temporary name beside `path` and renamed when complete.
Status WriteFilmStrip(const Trajectory& t, const std::string& path, int scale, size_t columns,
                      size_t max_tiles);

}  // namespace room3d
}  // namespace dpw
