#pragma once
/// @file
/// Headless offscreen rendering of a MuJoCo scene (OSMesa software GL + MuJoCo's offscreen
/// framebuffer), returning RGB images with the top row first.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace teleassist::render {

/// Rendering options. The defaults are the fast ones measured on this machine (640×480:
/// about 100 fps without multisampling and shadows, 18 fps with MJCF's defaults).
struct RenderOptions {
  int width = 640;       ///< image width (pixels), 1..4096
  int height = 480;      ///< image height (pixels), 1..4096
  std::string camera;    ///< a named model camera; empty: MuJoCo's default free camera
  int multisamples = 0;  ///< offscreen multisampling (vis.quality.offsamples)
  int shadow_size = 0;   ///< shadow map size (vis.quality.shadowsize); 0: shadows off
};

/// The names of the model's cameras, comma-separated ("none" when it has none).
std::string CameraNames(const mjModel* m);

/// An offscreen renderer for one model. It owns an OSMesa context, which is made current on the
/// calling thread by every Render() (one renderer per thread; contexts are not shared).
class Renderer {
 public:
  /// @throws core::FileFormatError(ModelLabel(m), "", "no camera 'x' (cameras: a, b)") for an
  ///         unknown camera; std::invalid_argument for a size out of range;
  ///         core::InternalError when OSMesa or MuJoCo's offscreen buffer cannot be created.
  /// The model's offscreen buffer is enlarged on a private copy when smaller than the image, so
  /// `m` is not modified; `m` must outlive the renderer.
  Renderer(const mjModel* m, const RenderOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders the scene of `d` into `rgb` (width·height·3 bytes, top row first, resized if needed).
  /// @pre mj_forward-level kinematics of d are current (sim::Forward leaves the trajectory as is).
  /// @throws sim::MujocoError on a MuJoCo error.
  void Render(mjData* d, std::vector<std::uint8_t>* rgb);

  int width() const { return width_; }
  int height() const { return height_; }
  /// The GL renderer string (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  const std::string& gl_renderer() const { return gl_renderer_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_ = 0;
  int height_ = 0;
  std::string gl_renderer_;
};

}  // namespace teleassist::render
