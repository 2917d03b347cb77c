#include "simulator/render.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <GLFW/glfw3.h>
#include <png.h>

namespace splitmpc::simulator {

bool writePngRgb(const std::string& path, const unsigned char* rgb, int width, int height) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  bool ok = png && info;
  if (ok && setjmp(png_jmpbuf(png))) ok = false;  // libpng reports errors by longjmp
  if (ok) {
    png_init_io(png, f);
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 3);
    png_write_info(png, info);
    for (int row = height - 1; row >= 0; --row)  // OpenGL rows are bottom-up
      png_write_row(png, const_cast<png_bytep>(rgb + static_cast<std::size_t>(row) * 3 * static_cast<std::size_t>(width)));
    png_write_end(png, nullptr);
  }
  png_destroy_write_struct(png ? &png : nullptr, info ? &info : nullptr);
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) std::remove(path.c_str());
  return ok;
}

struct Renderer::Impl {
  RenderOptions opt;
  GLFWwindow* window = nullptr;
  mjvCamera cam;
  mjvOption vopt;
  mjvScene scn;
  mjrContext con;
  std::vector<unsigned char> rgb;
  int rec_w = 0, rec_h = 0;
  long frames = 0;
  // mouse state for the interactive window
  bool left = false, right = false;
  double last_x = 0.0, last_y = 0.0;
  double scroll = 0.0;
  char caption[384] = "";
  bool target_active = false;
  mjtNum target[3] = {0, 0, 0};
  // Trails: per site a ring of the last `trail_points` positions (m, world), one per frame.
  int trail_points = 0;
  std::vector<mjtNum> trail;     // trail_sites x trail_points x 3
  std::vector<int> trail_count;  // per site: points stored (<= trail_points)
  long trail_next = 0;           // frames added so far (ring index = trail_next mod trail_points)
};

namespace {
void onScroll(GLFWwindow* w, double, double dy) {
  auto* impl = static_cast<Renderer::Impl*>(glfwGetWindowUserPointer(w));
  if (impl) impl->scroll += dy;
}
}  // namespace

Renderer::Renderer(const mjModel& m, const RenderOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  r.opt = options;
  if (!r.opt.record_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(r.opt.record_dir, ec);
    if (ec) throw std::runtime_error("--record: cannot create folder '" + r.opt.record_dir + "': " + ec.message());
  }
  if (!glfwInit())
    throw std::runtime_error("cannot initialise GLFW (no X display? run under `xvfb-run -a ...` for --record)");
  glfwWindowHint(GLFW_VISIBLE, r.opt.window ? GLFW_TRUE : GLFW_FALSE);
  r.window = glfwCreateWindow(r.opt.width, r.opt.height, "splitmpc simulator", nullptr, nullptr);
  if (!r.window) {
    glfwTerminate();
    throw std::runtime_error("cannot create a GLFW window / OpenGL context (no X display? try xvfb-run -a)");
  }
  glfwMakeContextCurrent(r.window);
  glfwSwapInterval(0);
  glfwSetWindowUserPointer(r.window, &r);
  glfwSetScrollCallback(r.window, onScroll);

  mjv_defaultCamera(&r.cam);
  mjv_defaultOption(&r.vopt);
  r.vopt.flags[mjVIS_CONTACTFORCE] = 1;  // the ground's forces on the feet
  r.vopt.flags[mjVIS_PERTFORCE] = 1;     // applied forces (xfrc_applied): the pushes on the trunk
  mjv_defaultScene(&r.scn);
  mjr_defaultContext(&r.con);
  mjv_makeScene(&m, &r.scn, 2000);
  mjr_makeContext(&m, &r.con, mjFONTSCALE_100);

  // Follow the base: tracking camera on body 1 (the base is the first body after the world).
  r.cam.type = mjCAMERA_TRACKING;
  r.cam.trackbodyid = 1;
  r.cam.distance = 2.0;
  r.cam.azimuth = 135.0;
  r.cam.elevation = -20.0;

  if (!(r.opt.trail_seconds > 0.0)) throw std::runtime_error("render: trail_seconds must be > 0");
  r.trail_points = std::max(2, static_cast<int>(r.opt.trail_seconds * r.opt.fps));
  r.trail.assign(r.opt.trail_sites.size() * static_cast<std::size_t>(r.trail_points) * 3, 0.0);
  r.trail_count.assign(r.opt.trail_sites.size(), 0);
  if (!r.opt.record_dir.empty()) {
    r.rec_w = std::min(r.opt.width, m.vis.global.offwidth);
    r.rec_h = std::min(r.opt.height, m.vis.global.offheight);
    r.rgb.resize(static_cast<std::size_t>(3 * r.rec_w * r.rec_h));
  }
}

Renderer::~Renderer() {
  if (!impl_) return;
  mjv_freeScene(&impl_->scn);
  mjr_freeContext(&impl_->con);
  if (impl_->window) glfwDestroyWindow(impl_->window);
  glfwTerminate();
}

long Renderer::framesWritten() const { return impl_->frames; }

void Renderer::setCaption(const char* caption) { std::snprintf(impl_->caption, sizeof impl_->caption, "%s", caption); }

void Renderer::setTarget(bool active, const double target[3]) {
  impl_->target_active = active;
  for (int k = 0; k < 3; ++k) impl_->target[k] = target[k];
}

namespace {

/// Appends a geom to the scene unless it is full (then it is left out of the frame).
mjvGeom* addGeom(mjvScene& scn, int type, const mjtNum size[3], const mjtNum pos[3], const float rgba[4]) {
  if (scn.ngeom >= scn.maxgeom) return nullptr;
  mjvGeom* g = scn.geoms + scn.ngeom++;
  mjv_initGeom(g, type, size, pos, nullptr, rgba);
  g->category = mjCAT_DECOR;
  return g;
}

/// The trails (capsules between consecutive points) and the target (a sphere) into the scene.
void addMarkers(Renderer::Impl& r, const mjData& d) {
  const auto P = static_cast<std::size_t>(r.trail_points);
  const std::size_t slot = static_cast<std::size_t>(r.trail_next % r.trail_points);
  for (std::size_t i = 0; i < r.opt.trail_sites.size(); ++i) {
    mjtNum* ring = r.trail.data() + i * P * 3;
    for (int k = 0; k < 3; ++k) ring[slot * 3 + k] = d.site_xpos[3 * r.opt.trail_sites[i] + k];
    r.trail_count[i] = std::min(r.trail_count[i] + 1, r.trail_points);
    const float rgba[4] = {1.0f, 0.6f, 0.1f, 0.8f};
    for (int n = 1; n < r.trail_count[i]; ++n) {  // from the newest point back
      const std::size_t a = (slot + P - static_cast<std::size_t>(n) + 1) % P, b = (slot + P - static_cast<std::size_t>(n)) % P;
      const mjtNum zero[3] = {0, 0, 0};
      mjvGeom* g = addGeom(r.scn, mjGEOM_CAPSULE, zero, zero, rgba);
      if (!g) break;
      mjv_makeConnector(g, mjGEOM_CAPSULE, 0.004, ring[a * 3], ring[a * 3 + 1], ring[a * 3 + 2], ring[b * 3],
                        ring[b * 3 + 1], ring[b * 3 + 2]);
    }
  }
  ++r.trail_next;
  if (r.target_active) {
    const mjtNum size[3] = {0.02, 0.02, 0.02};
    const float rgba[4] = {0.1f, 0.9f, 0.2f, 0.7f};
    addGeom(r.scn, mjGEOM_SPHERE, size, r.target, rgba);
  }
}

}  // namespace

bool Renderer::frame(const mjModel& m, mjData& d) {
  Impl& r = *impl_;
  glfwMakeContextCurrent(r.window);
  if (r.opt.window) {
    glfwPollEvents();
    if (glfwWindowShouldClose(r.window)) return false;
    // Mouse: left drag rotates, right drag zooms vertically / pans; wheel zooms.
    double x = 0.0, y = 0.0;
    glfwGetCursorPos(r.window, &x, &y);
    const bool left = glfwGetMouseButton(r.window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    const bool right = glfwGetMouseButton(r.window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    int w = 1, h = 1;
    glfwGetWindowSize(r.window, &w, &h);
    if ((left && r.left) || (right && r.right)) {
      const mjtMouse action = left ? mjMOUSE_ROTATE_V : mjMOUSE_MOVE_V;
      mjv_moveCamera(&m, action, (x - r.last_x) / h, (y - r.last_y) / h, &r.scn, &r.cam);
    }
    if (r.scroll != 0.0) {
      mjv_moveCamera(&m, mjMOUSE_ZOOM, 0.0, -0.05 * r.scroll, &r.scn, &r.cam);
      r.scroll = 0.0;
    }
    r.left = left;
    r.right = right;
    r.last_x = x;
    r.last_y = y;
  }
  mjv_updateScene(&m, &d, &r.vopt, nullptr, &r.cam, mjCAT_ALL, &r.scn);
  addMarkers(r, d);
  char label[512];  // the time, then the caption's lines (cut at the buffer's end)
  std::snprintf(label, sizeof label, "t = %.2f s%s%s", d.time, r.caption[0] ? "\n" : "", r.caption);
  if (!r.opt.record_dir.empty()) {
    mjr_setBuffer(mjFB_OFFSCREEN, &r.con);
    const mjrRect viewport = {0, 0, r.rec_w, r.rec_h};
    mjr_render(viewport, &r.scn, &r.con);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, label, nullptr, &r.con);
    mjr_readPixels(r.rgb.data(), nullptr, viewport, &r.con);
    char name[64];
    std::snprintf(name, sizeof name, "/frame_%06ld.png", r.frames);
    if (!writePngRgb(r.opt.record_dir + name, r.rgb.data(), r.rec_w, r.rec_h))
      throw std::runtime_error("--record: cannot write '" + r.opt.record_dir + name + "'");
    ++r.frames;
  }
  if (r.opt.window) {
    mjr_setBuffer(mjFB_WINDOW, &r.con);
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(r.window, &fw, &fh);
    const mjrRect viewport = {0, 0, fw, fh};
    mjr_render(viewport, &r.scn, &r.con);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, label, nullptr, &r.con);
    glfwSwapBuffers(r.window);
  }
  return true;
}

}  // namespace splitmpc::simulator
