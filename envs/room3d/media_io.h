// The file-writing half of trajectory_media: OpenCV's imgcodecs and videoio, built as a
// module (libdpw_room3d_media_io.so) that trajectory_media loads with dlopen on first use.
// Those two libraries pull in ~240 shared objects (codecs, GDAL, GStreamer, …) whose
// loading cost every dpw-worker start ~0.2 s of CPU, although only `dpw-worker render`
// writes pictures. The C interface below is the module's whole surface.
#pragma once

#include <cstddef>

#include <opencv2/core.hpp>

extern "C" {

// The module's entry points (resolved with dlsym by these names). Each returns 0 on
// success, else nonzero with a message in err[0..err_size) where given.

// Opens a Motion-JPEG AVI writer of `width` × `height` BGR frames at `fps`; *writer is the
// handle for the calls below.
int dpw_media_video_open(const char* path, double fps, int width, int height, void** writer);
// Appends one BGR frame.
int dpw_media_video_write(void* writer, const cv::Mat* frame);
// Finishes the file and frees the writer.
void dpw_media_video_close(void* writer);
// Writes `image` (BGR) to `path`, the format chosen by its extension.
int dpw_media_image_write(const char* path, const cv::Mat* image, char* err, size_t err_size);

}  // extern "C"

namespace dpw::room3d {

// The module's functions, loaded once (thread-safe). Value type.
struct MediaIo {
  int (*video_open)(const char*, double, int, int, void**) = nullptr;
  int (*video_write)(void*, const cv::Mat*) = nullptr;
  void (*video_close)(void*) = nullptr;
  int (*image_write)(const char*, const cv::Mat*, char*, size_t) = nullptr;
  const char* error = nullptr;  // why loading failed (then the pointers are null)
};

// Returns the loaded module, looked for at its build path, then beside the executable
// and in ../envs/room3d from it, then by name ($LD_LIBRARY_PATH); $DPW_MEDIA_MODULE
// names the file explicitly.
const MediaIo& LoadMediaIo();

}  // namespace dpw::room3d
