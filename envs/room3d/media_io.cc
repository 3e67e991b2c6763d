// The media module itself: see media_io.h. Linked into libdpw_room3d_media_io.so only.
#include "envs/room3d/media_io.h"

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

extern "C" {

int dpw_media_video_open(const char* path, double fps, int width, int height, void** writer) {
  auto* w = new cv::VideoWriter(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                                cv::Size(width, height), true);
  if (!w->isOpened()) {
    delete w;
    *writer = nullptr;
    return 1;
  }
  *writer = w;
  return 0;
}

int dpw_media_video_write(void* writer, const cv::Mat* frame) {
  static_cast<cv::VideoWriter*>(writer)->write(*frame);
  return 0;
}

void dpw_media_video_close(void* writer) {
  auto* w = static_cast<cv::VideoWriter*>(writer);
  w->release();
  delete w;
}

int dpw_media_image_write(const char* path, const cv::Mat* image, char* err, size_t err_size) {
  try {
    if (cv::imwrite(path, *image)) return 0;
    if (err && err_size) err[0] = '\0';
  } catch (const cv::Exception& e) {
    if (err && err_size) std::snprintf(err, err_size, "%s", e.what());
  }
  return 1;
}

}  // extern "C"
