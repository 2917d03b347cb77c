#pragma once
// Watching a run: a GLFW window (--viewer) and/or PNG frames rendered offscreen (--record DIR),
// both showing the robot, the floor, the contact forces, the pushes on the trunk (arrows of
// xfrc_applied), the end-effectors' trails and the operator's end-effector target, and a caption.
// Both need an X display (a real one or Xvfb: `xvfb-run -a splitmpc_simulator --record out/`);
// the simulator itself stays headless by default and does not link this library's GL code.

#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace splitmpc::simulator {

struct RenderOptions {
  bool window = false;         // open a visible, interactive window
  std::string record_dir;      // non-empty: write frame_000000.png, ... there
  double fps = 30.0;           // frames per simulated second
  int width = 1280;            // px; recorded frames are at most the model's offscreen buffer size
  int height = 720;            // px
  std::vector<int> trail_sites;  // MuJoCo site ids whose path is drawn (the end-effectors)
  double trail_seconds = 3.0;    // s of simulated time a trail shows, > 0
};

/// GLFW + MuJoCo renderer following the robot's base with the model's "track" camera view.
/// Throws std::runtime_error when no display is available or the output folder cannot be made.
class Renderer {
 public:
  Renderer(const mjModel& m, const RenderOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders the current mjData (window and/or PNG). Returns false once the window is closed.
  bool frame(const mjModel& m, mjData& d);
  /// PNG frames written so far.
  long framesWritten() const;
  /// Text shown under the time in the top left corner from the next frame on (lines separated
  /// by '\n', cut at 383 bytes; copied without allocating); e.g. the robot, the controller's mode
  /// and the command in force.
  void setCaption(const char* caption);
  /// The operator's end-effector target (world, m), drawn as a sphere while `active`.
  void setTarget(bool active, const double target[3]);

  struct Impl;  // GLFW window, MuJoCo scene and context (opaque)

 private:
  std::unique_ptr<Impl> impl_;
};

/// Writes an 8-bit RGB image (rows bottom-up as OpenGL returns them) as a PNG file. Returns false
/// (and leaves no partial file behind) on error.
bool writePngRgb(const std::string& path, const unsigned char* rgb, int width, int height);

}  // namespace splitmpc::simulator
