// The room3d renderer: draws the room and the flag seen from the robot's camera with
// OSMesa (software GL, Mesa llvmpipe) into an RGBA buffer the renderer owns.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "common/box.h"
#include "common/status.h"
#include "envs/room3d/room_geometry.h"

namespace dpw {
namespace room3d {

// Largest accepted image side, pixels.
inline constexpr int kMaxImageSide = 4096;

// One OSMesa context, its frame buffer and the scene's display lists, created once.
// Render() makes the context current on the calling thread when it is not already, so
// several renderers may share a thread; a renderer must be used by one thread at a time
// (use one per thread). Not copyable, not movable (held by unique_ptr).
class RoomRenderer {
 public:
  // Returns a renderer of `geometry` drawing width × height frames, or an error: invalid
  // geometry, a size outside [1, kMaxImageSide], or an OSMesa/GL failure (named). Sets
  // LP_NUM_THREADS=0 (llvmpipe renders in the calling thread) before the first context is
  // created, unless it is already set.
  static StatusOr<std::unique_ptr<RoomRenderer>> Create(const RoomGeometry& geometry, int width,
                                                        int height);
  ~RoomRenderer();
  RoomRenderer(const RoomRenderer&) = delete;
  RoomRenderer& operator=(const RoomRenderer&) = delete;

  // Draws the scene seen from `robot` with the flag at `flag` and returns the frame:
  // width × height RGBA pixels, 4 bytes each, row 0 the top row, column 0 the left.
  // The pointer stays valid (and is overwritten by the next call) for the renderer's life.
  // The near clip plane is z_near (0.05 m) away: keep the camera at least 1.3 · z_near
  // (0.07 m) inside the walls and outside the flag, or it sees through them.
  const uint8_t* Render(const Pose& robot, const Vec<2>& flag);

  int width() const { return width_; }
  int height() const { return height_; }
  const RoomGeometry& geometry() const { return geometry_; }

 private:
  struct Gl;  // the OSMesa context handle (keeps GL headers out of this header)
  RoomRenderer(const RoomGeometry& geometry, int width, int height);
  bool MakeCurrent();

  RoomGeometry geometry_;
  int width_, height_;
  std::vector<uint8_t> frame_;
  std::unique_ptr<Gl> gl_;
  unsigned room_list_ = 0, flag_list_ = 0;
  Eigen::Matrix4d projection_;
};

namespace internal {
// For the benchmark's bare draw: compile the room (floor, ceiling, walls) and the flag
// (at the origin) into two display lists of the current GL context, with the renderer's
// exact geometry. Returns the list names in *room and *flag.
void CompileSceneLists(const RoomGeometry& g, unsigned* room, unsigned* flag);
// Sets the GL state the renderer uses (depth test, flat shading, viewport, pixel store).
void SetRenderState(int width, int height);
}  // namespace internal

}  // namespace room3d
}  // namespace dpw
