#include "envs/room3d/trajectory_media.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "common/partial_file.h"
#include "envs/room3d/media_io.h"

namespace dpw {
namespace room3d {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kCaption = 22;  // caption line height, pixels

// The top-down map: world (x, y) → pixel, north (+y) up.
struct MapView {
  double k = 1.0;  // pixels per metre
  int pad = 4;
  double size = 10.0;
  cv::Point At(double x, double y) const {
    return {static_cast<int>(std::lround(pad + x * k)),
            static_cast<int>(std::lround(pad + (size - y) * k))};
  }
};

void DrawMap(const Trajectory& t, size_t i, cv::Mat map) {
  const Room3dConfig& c = t.config;
  MapView m;
  m.size = c.room_size;
  m.pad = std::max(3, map.rows / 40);
  m.k = (map.rows - 2.0 * m.pad) / c.room_size;
  map.setTo(cv::Scalar(40, 40, 40));
  cv::rectangle(map, m.At(0, c.room_size), m.At(c.room_size, 0), cv::Scalar(225, 225, 225),
                cv::FILLED);
  cv::rectangle(map, m.At(0, c.room_size), m.At(c.room_size, 0), cv::Scalar(120, 90, 60),
                std::max(1, map.rows / 80));
  const int thin = std::max(1, map.rows / 120);
  // The flag, the start, the path so far.
  cv::circle(map, m.At(t.flag[0], t.flag[1]), std::max(2, static_cast<int>(c.flag_radius * m.k)),
             cv::Scalar(30, 30, 220), cv::FILLED, cv::LINE_AA);
  const Pose& start = t.frames.front().pose;
  cv::circle(map, m.At(start.x, start.y), std::max(2, thin * 2), cv::Scalar(60, 160, 60),
             cv::FILLED, cv::LINE_AA);
  std::vector<cv::Point> path;
  for (size_t j = 0; j <= i && j < t.frames.size(); ++j)
    path.push_back(m.At(t.frames[j].pose.x, t.frames[j].pose.y));
  if (path.size() > 1) cv::polylines(map, path, false, cv::Scalar(200, 110, 20), thin, cv::LINE_AA);
  // The robot, its heading and its horizontal field of view.
  const Pose& p = t.frames[i].pose;
  const double aspect = static_cast<double>(c.width) / static_cast<double>(c.height);
  const double half_fov = std::atan(std::tan(c.fov_y * kPi / 360.0) * aspect);
  const double ray = 0.18 * c.room_size;
  for (double a : {p.theta - half_fov, p.theta + half_fov}) {
    cv::line(map, m.At(p.x, p.y), m.At(p.x + ray * std::cos(a), p.y + ray * std::sin(a)),
             cv::Scalar(150, 150, 150), thin, cv::LINE_AA);
  }
  cv::circle(map, m.At(p.x, p.y), std::max(2, static_cast<int>(c.robot_radius * m.k)),
             cv::Scalar(40, 40, 40), thin, cv::LINE_AA);
  const double nose = 2.0 * c.robot_radius;
  cv::line(map, m.At(p.x, p.y),
           m.At(p.x + nose * std::cos(p.theta), p.y + nose * std::sin(p.theta)),
           cv::Scalar(40, 40, 40), thin, cv::LINE_AA);
}

}  // namespace

cv::Mat ComposeFrame(const Trajectory& t, size_t i, int scale) {
  const Room3dConfig& c = t.config;
  const TrajectoryFrame& f = t.frames[i];
  const int vw = static_cast<int>(c.width) * scale, vh = static_cast<int>(c.height) * scale;
  const int side = vh;
  cv::Mat out(vh + kCaption, vw + side, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Mat rgba(static_cast<int>(c.height), static_cast<int>(c.width), CV_8UC4,
                     const_cast<uint8_t*>(f.rgba.data()));
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  cv::resize(bgr, out(cv::Rect(0, 0, vw, vh)), cv::Size(vw, vh), 0, 0, cv::INTER_NEAREST);
  DrawMap(t, i, out(cv::Rect(vw, 0, side, vh)));
  char caption[128];
  if (f.step == 0) {
    std::snprintf(caption, sizeof caption, "start%s", f.visible ? "  flag seen" : "");
  } else {
    std::snprintf(caption, sizeof caption, "step %lld  r %+g  return %g%s",
                  static_cast<long long>(f.step), f.reward, f.total,
                  f.visible ? "  flag seen" : "");
  }
  const double font = std::min(0.45, 0.0021 * out.cols + 0.1);
  cv::putText(out, caption, cv::Point(4, vh + kCaption - 7), cv::FONT_HERSHEY_SIMPLEX, font,
              cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
  return out;
}

Status WriteVideo(const Trajectory& t, const std::string& path, double fps, int scale) {
  if (t.frames.empty()) return Status::InvalidArgument("video: no frames to write");
  const MediaIo& io = LoadMediaIo();
  if (io.error) return Status::IoError("cannot write video " + path + ": " + io.error);
  const cv::Mat first = ComposeFrame(t, 0, scale);
  PartialFile part(path, /*keep_extension=*/true);  // OpenCV picks the format by it
  void* writer = nullptr;
  if (io.video_open(part.temp().c_str(), fps, first.cols, first.rows, &writer) != 0)
    return Status::IoError("cannot write video " + path + " (Motion-JPEG AVI)");
  io.video_write(writer, &first);
  for (size_t i = 1; i < t.frames.size(); ++i) {
    const cv::Mat f = ComposeFrame(t, i, scale);
    io.video_write(writer, &f);
  }
  // Hold the last frame for a second.
  const cv::Mat last = ComposeFrame(t, t.frames.size() - 1, scale);
  for (int k = 0; k < static_cast<int>(std::ceil(fps)); ++k) io.video_write(writer, &last);
  io.video_close(writer);
  return part.Commit();
}

std::vector<size_t> StripFrames(size_t frames, size_t max_tiles) {
  std::vector<size_t> out;
  if (frames == 0 || max_tiles == 0) return out;
  if (frames <= max_tiles) {
    for (size_t i = 0; i < frames; ++i) out.push_back(i);
    return out;
  }
  if (max_tiles == 1) return {frames - 1};
  for (size_t j = 0; j < max_tiles; ++j) {
    const size_t i = static_cast<size_t>(
        std::llround(static_cast<double>(j) * (frames - 1) / static_cast<double>(max_tiles - 1)));
    if (out.empty() || out.back() != i) out.push_back(i);
  }
  return out;
}

Status WriteFilmStrip(const Trajectory& t, const std::string& path, int scale, size_t columns,
                      size_t max_tiles) {
  const std::vector<size_t> shown = StripFrames(t.frames.size(), max_tiles);
  if (shown.empty()) return Status::InvalidArgument("film strip: no frames to draw");
  columns = std::max<size_t>(1, std::min(columns, shown.size()));
  const size_t rows = (shown.size() + columns - 1) / columns;
  const cv::Mat probe = ComposeFrame(t, 0, scale);
  const int gap = 6;
  cv::Mat strip(static_cast<int>(rows) * (probe.rows + gap) + gap,
                static_cast<int>(columns) * (probe.cols + gap) + gap, CV_8UC3,
                cv::Scalar(255, 255, 255));
  for (size_t k = 0; k < shown.size(); ++k) {
    const int r = static_cast<int>(k / columns), c = static_cast<int>(k % columns);
    const cv::Mat tile = ComposeFrame(t, shown[k], scale);
    tile.copyTo(strip(cv::Rect(gap + c * (probe.cols + gap), gap + r * (probe.rows + gap),
                               tile.cols, tile.rows)));
  }
  const MediaIo& io = LoadMediaIo();
  if (io.error) return Status::IoError("cannot write film strip " + path + ": " + io.error);
  PartialFile part(path, /*keep_extension=*/true);  // OpenCV picks the format by it
  char err[512] = {0};
  if (io.image_write(part.temp().c_str(), &strip, err, sizeof err) != 0)
    return Status::IoError("cannot write film strip " + path +
                           (err[0] ? std::string(": ") + err : ""));
  return part.Commit();
}

}  // namespace room3d
}  // namespace dpw
