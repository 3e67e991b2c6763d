#include "envs/room3d/renderer.h"

#include <GL/osmesa.h>

#include <cmath>
#include <cstdlib>
#include <mutex>
#include <string>

#include "common/sanitizer.h"

namespace dpw {
namespace room3d {

// Under -DDPW_SANITIZE=ON: Mesa's OSMesa keeps one framebuffer record per context made
// current in a global list it never frees (a bounded leak inside libOSMesa, one per
// context, none per frame). Every program that renders (tests, dpw-worker) suppresses
// leaks whose stack is in libOSMesa only; every other leak is still reported. This file
// is linked into each program that renders in-process, so the hook lives here; dpw-worker
// renders through the room3d module, and its loader (worker/room3d/room3d_module_loader.cc)
// defines the same hook in the executable, where LSan looks for it. Weak: a program may
// link both.
#if defined(DPW_ADDRESS_SANITIZER)
extern "C" __attribute__((weak)) const char* __lsan_default_suppressions() {
  return "leak:libOSMesa.so\n";
}
#endif

struct RoomRenderer::Gl {
  OSMesaContext ctx = nullptr;
};

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kFlagSegments = 32;

void Color(const Rgb8& c) { glColor3ub(c.r, c.g, c.b); }

// Quad with corners a, b, c, d (counter-clockwise from inside the room).
void Quad(const Rgb8& c, const double* a, const double* b, const double* cc, const double* d) {
  Color(c);
  glBegin(GL_QUADS);
  glVertex3dv(a);
  glVertex3dv(b);
  glVertex3dv(cc);
  glVertex3dv(d);
  glEnd();
}

}  // namespace

namespace internal {

void CompileSceneLists(const RoomGeometry& g, unsigned* room, unsigned* flag) {
  const double s = g.room_size, h = g.wall_height;
  // Corners: floor p0..p3, ceiling q0..q3.
  const double p0[3] = {0, 0, 0}, p1[3] = {s, 0, 0}, p2[3] = {s, s, 0}, p3[3] = {0, s, 0};
  const double q0[3] = {0, 0, h}, q1[3] = {s, 0, h}, q2[3] = {s, s, h}, q3[3] = {0, s, h};
  *room = glGenLists(2);
  *flag = *room + 1;
  glNewList(*room, GL_COMPILE);
  Quad(g.floor_color, p0, p1, p2, p3);
  Quad(g.ceiling_color, q0, q3, q2, q1);
  Quad(g.wall_colors[0], p0, q0, q1, p1);  // y = 0
  Quad(g.wall_colors[1], p1, q1, q2, p2);  // x = s
  Quad(g.wall_colors[2], p2, q2, q3, p3);  // y = s
  Quad(g.wall_colors[3], p3, q3, q0, p0);  // x = 0
  glEndList();

  glNewList(*flag, GL_COMPILE);
  Color(g.flag_color);
  const double r = g.flag_radius, fh = g.flag_height;
  glBegin(GL_QUAD_STRIP);
  for (int i = 0; i <= kFlagSegments; ++i) {
    const double a = 2.0 * kPi * (i % kFlagSegments) / kFlagSegments;
    glVertex3d(r * std::cos(a), r * std::sin(a), fh);  // top first: front faces CCW
    glVertex3d(r * std::cos(a), r * std::sin(a), 0.0);
  }
  glEnd();
  glBegin(GL_TRIANGLE_FAN);  // top cap (the bottom stands on the floor, unseen)
  glVertex3d(0.0, 0.0, fh);
  for (int i = 0; i <= kFlagSegments; ++i) {
    const double a = 2.0 * kPi * (i % kFlagSegments) / kFlagSegments;
    glVertex3d(r * std::cos(a), r * std::sin(a), fh);
  }
  glEnd();
  glEndList();
}

void SetRenderState(int width, int height) {
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 of the buffer is the top of the image
  glViewport(0, 0, width, height);
  glDisable(GL_LIGHTING);
  glDisable(GL_DITHER);
  glDisable(GL_MULTISAMPLE);
  // No depth buffer: seen from inside, the room's six faces (wound counter-clockwise from
  // inside) cover every pixel exactly once, and the flag, inside the room, is drawn after
  // them with its back faces culled (a convex solid's front faces never overlap).
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  glShadeModel(GL_FLAT);
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
}

}  // namespace internal

StatusOr<std::unique_ptr<RoomRenderer>> RoomRenderer::Create(const RoomGeometry& geometry,
                                                             int width, int height) {
  if (Status st = geometry.Validate(); !st.ok()) return st;
  if (width < 1 || width > kMaxImageSide || height < 1 || height > kMaxImageSide) {
    return Status::InvalidArgument("room3d renderer: image size " + std::to_string(width) + "x" +
                                   std::to_string(height) + " outside [1, " +
                                   std::to_string(kMaxImageSide) + "]");
  }
  static std::once_flag env_once;
  std::call_once(env_once, [] { setenv("LP_NUM_THREADS", "0", /*overwrite=*/0); });

  std::unique_ptr<RoomRenderer> r(new RoomRenderer(geometry, width, height));
  r->gl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, /*depthBits=*/0, 0, 0, nullptr);
  if (r->gl_->ctx == nullptr) {
    return Status::Internal("room3d renderer: OSMesaCreateContextExt(RGBA) failed");
  }
  if (!r->MakeCurrent()) {
    return Status::Internal("room3d renderer: OSMesaMakeCurrent failed for " +
                            std::to_string(width) + "x" + std::to_string(height));
  }
  internal::SetRenderState(width, height);
  internal::CompileSceneLists(geometry, &r->room_list_, &r->flag_list_);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(r->projection_.data());
  glMatrixMode(GL_MODELVIEW);
  if (GLenum e = glGetError(); e != GL_NO_ERROR || r->room_list_ == 0) {
    return Status::Internal("room3d renderer: GL setup failed (glGetError " + std::to_string(e) +
                            ")");
  }
  return r;
}

RoomRenderer::RoomRenderer(const RoomGeometry& geometry, int width, int height)
    : geometry_(geometry),
      width_(width),
      height_(height),
      frame_(static_cast<size_t>(width) * height * 4, 0),
      gl_(new Gl),
      projection_(ProjectionMatrix(geometry, static_cast<double>(width) / height)) {}

RoomRenderer::~RoomRenderer() {
  if (gl_->ctx == nullptr) return;
  if (OSMesaGetCurrentContext() == gl_->ctx) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(gl_->ctx);
}

bool RoomRenderer::MakeCurrent() {
  if (OSMesaGetCurrentContext() == gl_->ctx) return true;
  if (!OSMesaMakeCurrent(gl_->ctx, frame_.data(), GL_UNSIGNED_BYTE, width_, height_)) return false;
  OSMesaPixelStore(OSMESA_Y_UP, 0);
  return true;
}

const uint8_t* RoomRenderer::Render(const Pose& robot, const Vec<2>& flag) {
  if (!MakeCurrent()) return frame_.data();  // cannot happen once Create succeeded
  const Eigen::Matrix4d view = ViewMatrix(geometry_, robot);
  const Eigen::Matrix4d flag_mv = view * FlagModelMatrix(flag);
  glClear(GL_COLOR_BUFFER_BIT);  // every pixel is drawn anyway; black shows a gap
  glLoadMatrixd(view.data());
  glCallList(room_list_);
  glLoadMatrixd(flag_mv.data());
  glCallList(flag_list_);
  glFinish();
  return frame_.data();
}

}  // namespace room3d
}  // namespace dpw
