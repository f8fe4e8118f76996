#pragma once
/// @file
/// The live teleoperation window: a GLFW window with MuJoCo's own rendering (mjr_) into it, the
/// person's input gathered from its callbacks, and a status overlay. One window per process, used
/// from the thread that created it (GLFW's rule).

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace teleassist::live {

/// No X display (DISPLAY unset, or glfwInit / the window failed): `teleassist live` exits 69.
class NoDisplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct WindowOptions {
  int width = 640, height = 480;
  std::string camera = "overview";  ///< a model camera; empty: MuJoCo's free camera
  std::string title = "teleassist live";
};

/// What the person did since the last TakeInput().
struct InputEvents {
  double drag_x = 0, drag_y = 0;      ///< left-button drag (pixels; y down)
  double rotate_x = 0, rotate_y = 0;  ///< the same with Shift held, or the right button
  double scroll = 0;                  ///< wheel notches (+: away from the camera)
  std::vector<int> keys;              ///< GLFW key codes pressed (and repeated)
  bool close_requested = false;       ///< the window's close button
};

/// A geom drawn into the view on top of the model (decor: the hand target, the command, the
/// predictive display's ghost): a sphere of `size[0]` by default, or any mjtGeom with its
/// half-sizes and orientation.
struct Marker {
  double pos[3] = {0, 0, 0};
  int type = mjGEOM_SPHERE;                     ///< mjtGeom
  double size[3] = {0.015, 0.015, 0.015};       ///< MuJoCo's geom sizes (sphere: radius first)
  double mat[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< orientation in W (row-major)
  float rgba[4] = {0.2f, 0.9f, 0.2f, 0.6f};
};

class Window {
 public:
  /// Keeps its own copy of `m`: it draws the mjData of any model of the same structure (a
  /// restarted trial's fresh model). @throws NoDisplayError; std::runtime_error
  /// (core::InternalError) on a MuJoCo/GL failure.
  Window(const mjModel* m, const WindowOptions& options);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  /// Processes pending window events (non-blocking).
  void Poll();
  InputEvents TakeInput();

  /// Draws `scene_data` (the perceived remote scene) from the camera, an optional inset with
  /// `inset_data` (the true scene) in the lower right, and the status overlay (two columns:
  /// labels, values); does not swap.
  void Draw(mjData* scene_data, mjData* inset_data, const std::string& labels,
            const std::string& values, const std::vector<Marker>& markers = {});
  void Swap();
  /// The drawn back buffer, RGB, top row first (call after Draw, before Swap).
  void ReadPixels(std::vector<std::uint8_t>* rgb);
  /// The camera's frame in W: right, up and forward (view direction) unit vectors.
  void CameraAxes(const mjData* d, double right[3], double up[3], double forward[3]) const;

  int width() const { return width_; }
  int height() const { return height_; }
  const std::string& gl_renderer() const { return gl_renderer_; }

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  int width_ = 0, height_ = 0;
  std::string gl_renderer_;
};

}  // namespace teleassist::live
