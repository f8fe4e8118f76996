// The live window: GLFW for the window and input, MuJoCo's mjr_ for drawing (window.hpp).
#include "teleassist/live/window.hpp"

#include <GLFW/glfw3.h>

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "teleassist/core/error.hpp"
#include "teleassist/sim/handlers.hpp"
#include "teleassist/sim/simulation.hpp"

namespace teleassist::live {
namespace {

constexpr int kMaxGeoms = 10000;  // visual geoms per scene

}  // namespace

struct Window::Impl {
  mjModel* m = nullptr;  // the window's own copy (a restarted trial composes a new model)
  GLFWwindow* window = nullptr;
  bool glfw_initialised = false;
  mjvScene scene, inset_scene;
  mjvCamera camera, inset_camera;
  mjvOption option;
  mjrContext context;
  bool made = false;
  InputEvents input;
  bool left = false, right = false;
  double last_x = 0, last_y = 0;
  std::vector<std::uint8_t> raw;

  ~Impl() {
    if (made) {
      mjr_freeContext(&context);
      mjv_freeScene(&scene);
      mjv_freeScene(&inset_scene);
    }
    if (m != nullptr) mj_deleteModel(m);
    if (window != nullptr) glfwDestroyWindow(window);
    if (glfw_initialised) glfwTerminate();
  }

  static Impl* Of(GLFWwindow* w) { return static_cast<Impl*>(glfwGetWindowUserPointer(w)); }
};

Window::Window(const mjModel* m, const WindowOptions& options)
    : impl_(std::make_unique<Impl>()), width_(options.width), height_(options.height) {
  sim::InstallHandlers();
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    throw NoDisplayError("no display: set DISPLAY or run under xvfb-run");
  }
  Impl& impl = *impl_;
  glfwSetErrorCallback(nullptr);
  if (glfwInit() != GLFW_TRUE) {
    throw NoDisplayError("no display: set DISPLAY or run under xvfb-run (glfwInit failed on '" +
                         std::string(display) + "')");
  }
  impl.glfw_initialised = true;
  glfwWindowHint(GLFW_SAMPLES, 0);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
  glfwWindowHint(GLFW_DOUBLEBUFFER, GLFW_TRUE);
  impl.window = glfwCreateWindow(width_, height_, options.title.c_str(), nullptr, nullptr);
  if (impl.window == nullptr) {
    throw NoDisplayError("no display: set DISPLAY or run under xvfb-run (no GL window on '" +
                         std::string(display) + "')");
  }
  glfwMakeContextCurrent(impl.window);
  glfwSwapInterval(0);  // the simulation paces itself; never block on vsync
  // glGetString through the context's own loader: a process that also made a batch renderer has
  // libOSMesa loaded globally (render/osmesa.cpp), whose gl* symbols could shadow libGL's
  using GetString = const unsigned char* (*)(unsigned int);
  if (auto get = reinterpret_cast<GetString>(glfwGetProcAddress("glGetString"))) {
    if (const unsigned char* name = get(GL_RENDERER)) {
      gl_renderer_ = reinterpret_cast<const char*>(name);
    }
  }
  glfwGetFramebufferSize(impl.window, &width_, &height_);

  impl.camera = sim::ModelCamera(m, options.camera);
  impl.inset_camera = impl.camera;
  mjv_defaultOption(&impl.option);
  mjv_defaultScene(&impl.scene);
  mjv_defaultScene(&impl.inset_scene);
  mjr_defaultContext(&impl.context);
  mjModel* copy = nullptr;
  sim::CallMujoco("mj_copyModel", [&copy, m] { copy = mj_copyModel(nullptr, m); });
  copy->vis.quality.offsamples = 0;
  copy->vis.quality.shadowsize = 0;  // llvmpipe: shadows halve the frame rate
  Impl* p = &impl;
  try {
    sim::CallMujoco("mjr_makeContext", [copy, p] {
      mjv_makeScene(copy, &p->scene, kMaxGeoms);
      mjv_makeScene(copy, &p->inset_scene, kMaxGeoms);
      mjr_makeContext(copy, &p->context, mjFONTSCALE_100);
    });
  } catch (...) {
    mj_deleteModel(copy);
    throw;
  }
  impl.m = copy;
  impl.made = true;
  impl.scene.flags[mjRND_SHADOW] = 0;
  impl.inset_scene.flags[mjRND_SHADOW] = 0;
  mjr_setBuffer(mjFB_WINDOW, &impl.context);
  impl.raw.resize(static_cast<std::size_t>(width_) * height_ * 3);

  glfwSetWindowUserPointer(impl.window, &impl);
  glfwSetKeyCallback(impl.window, [](GLFWwindow* w, int key, int, int action, int) {
    if (action == GLFW_PRESS || action == GLFW_REPEAT) Impl::Of(w)->input.keys.push_back(key);
  });
  glfwSetMouseButtonCallback(impl.window, [](GLFWwindow* w, int button, int action, int) {
    Impl* s = Impl::Of(w);
    const bool down = action == GLFW_PRESS;
    if (button == GLFW_MOUSE_BUTTON_LEFT) s->left = down;
    if (button == GLFW_MOUSE_BUTTON_RIGHT) s->right = down;
    // no glfwGetCursorPos here: it asks the server for the pointer now, ahead of the motion events
    // still queued; the drag's base is the last motion event's position (cursor callback)
  });
  glfwSetCursorPosCallback(impl.window, [](GLFWwindow* w, double x, double y) {
    Impl* s = Impl::Of(w);
    const double dx = x - s->last_x, dy = y - s->last_y;
    s->last_x = x;
    s->last_y = y;
    if (!s->left && !s->right) return;
    const bool shift = glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
                       glfwGetKey(w, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
    if (s->right || shift) {
      s->input.rotate_x += dx;
      s->input.rotate_y += dy;
    } else {
      s->input.drag_x += dx;
      s->input.drag_y += dy;
    }
  });
  glfwSetScrollCallback(impl.window,
                        [](GLFWwindow* w, double, double dy) { Impl::Of(w)->input.scroll += dy; });
}

Window::~Window() = default;

void Window::Poll() {
  glfwPollEvents();
  if (glfwWindowShouldClose(impl_->window)) impl_->input.close_requested = true;
}

InputEvents Window::TakeInput() {
  InputEvents e = std::move(impl_->input);
  impl_->input = InputEvents{};
  impl_->input.keys.reserve(16);
  return e;
}

void Window::Draw(mjData* scene_data, mjData* inset_data, const std::string& labels,
                  const std::string& values, const std::vector<Marker>& markers) {
  Impl& impl = *impl_;
  const mjrRect viewport = {0, 0, width_, height_};
  mjv_updateScene(impl.m, scene_data, &impl.option, nullptr, &impl.camera, mjCAT_ALL, &impl.scene);
  for (const Marker& marker : markers) {
    if (impl.scene.ngeom >= impl.scene.maxgeom) break;
    mjvGeom* g = impl.scene.geoms + impl.scene.ngeom++;
    mjv_initGeom(g, marker.type, marker.size, marker.pos, marker.mat, marker.rgba);
    g->category = mjCAT_DECOR;
  }
  mjr_setBuffer(mjFB_WINDOW, &impl.context);
  mjr_render(viewport, &impl.scene, &impl.context);
  if (inset_data != nullptr) {
    const mjrRect inset = {width_ - width_ / 3 - 4, 4, width_ / 3, height_ / 3};
    mjv_updateScene(impl.m, inset_data, &impl.option, nullptr, &impl.inset_camera, mjCAT_ALL,
                    &impl.inset_scene);
    mjr_render(inset, &impl.inset_scene, &impl.context);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, inset, "true scene (no delay)", nullptr,
                &impl.context);
  }
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, labels.c_str(), values.c_str(),
              &impl.context);
}

void Window::Swap() { glfwSwapBuffers(impl_->window); }

void Window::ReadPixels(std::vector<std::uint8_t>* rgb) {
  Impl& impl = *impl_;
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_readPixels(impl.raw.data(), nullptr, viewport, &impl.context);
  const std::size_t row = static_cast<std::size_t>(width_) * 3;
  rgb->resize(row * height_);
  for (int y = 0; y < height_; ++y) {
    std::memcpy(rgb->data() + row * y, impl.raw.data() + row * (height_ - 1 - y), row);
  }
}

void Window::CameraAxes(const mjData* d, double right[3], double up[3], double forward[3]) const {
  const Impl& impl = *impl_;
  if (impl.camera.type == mjCAMERA_FIXED) {
    const mjtNum* x = d->cam_xmat + 9 * impl.camera.fixedcamid;
    for (int i = 0; i < 3; ++i) {
      right[i] = x[3 * i + 0];
      up[i] = x[3 * i + 1];
      forward[i] = -x[3 * i + 2];
    }
    return;
  }
  // the free camera: from its azimuth and elevation (degrees)
  const double az = impl.camera.azimuth * M_PI / 180, el = impl.camera.elevation * M_PI / 180;
  forward[0] = std::cos(el) * std::cos(az);
  forward[1] = std::cos(el) * std::sin(az);
  forward[2] = std::sin(el);
  right[0] = std::sin(az);
  right[1] = -std::cos(az);
  right[2] = 0;
  mju_cross(up, right, forward);
}

}  // namespace teleassist::live
