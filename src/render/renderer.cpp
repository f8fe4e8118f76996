#include "teleassist/render/renderer.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "osmesa.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/sim/handlers.hpp"
#include "teleassist/sim/simulation.hpp"

namespace teleassist::render {
namespace {

constexpr int kMaxSize = 8192;    // well inside llvmpipe's framebuffer limit
constexpr int kMaxGeoms = 10000;  // visual geoms in the scene

}  // namespace

struct Renderer::Impl {
  const mjModel* m = nullptr;
  const internal::OsMesa* osmesa = nullptr;  // loaded by the constructor
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> gl_buffer;  // OSMesa's (unused) window buffer
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  bool scene_made = false;
  bool context_made = false;
  std::vector<std::uint8_t> raw;  // mjr_readPixels output, bottom row first

  void MakeCurrent(int width, int height) {
    if (osmesa->GetCurrentContext() == gl) return;
    if (!osmesa->MakeCurrent(gl, gl_buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
      throw core::InternalError("render: OSMesaMakeCurrent failed");
    }
  }
  ~Impl() {
    if (gl != nullptr) osmesa->MakeCurrent(gl, gl_buffer.data(), GL_UNSIGNED_BYTE, 1, 1);
    if (context_made) mjr_freeContext(&context);
    if (scene_made) mjv_freeScene(&scene);
    if (gl != nullptr) osmesa->DestroyContext(gl);
  }
};

std::string CameraNames(const mjModel* m) { return sim::ObjectNames(m, mjOBJ_CAMERA); }

Renderer::Renderer(const mjModel* m, const RenderOptions& options)
    : impl_(std::make_unique<Impl>()), width_(options.width), height_(options.height) {
  sim::InstallHandlers();
  if (width_ < 1 || width_ > kMaxSize || height_ < 1 || height_ > kMaxSize) {
    throw std::invalid_argument("render::Renderer(): image size " + std::to_string(width_) + "x" +
                                std::to_string(height_) + " out of range 1..." +
                                std::to_string(kMaxSize));
  }
  if (options.multisamples < 0 || options.shadow_size < 0) {
    throw std::invalid_argument("render::Renderer(): negative multisamples or shadow size");
  }
  Impl& impl = *impl_;
  impl.m = m;

  // the camera: a named fixed camera, or MuJoCo's default free camera
  impl.camera = sim::ModelCamera(m, options.camera);

  // an OSMesa context current on this thread
  impl.osmesa = &internal::LoadOsMesa();
  impl.gl = impl.osmesa->CreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (impl.gl == nullptr) throw core::InternalError("render: OSMesaCreateContextExt failed");
  impl.gl_buffer.resize(static_cast<std::size_t>(width_) * height_ * 4);
  impl.MakeCurrent(width_, height_);
  if (const unsigned char* name = impl.osmesa->GetString(GL_RENDERER)) {
    gl_renderer_ = reinterpret_cast<const char*>(name);
  }

  // MuJoCo's offscreen buffer is sized from vis.global.offwidth/offheight: set them (and the
  // fast quality settings) on a private copy of the model, used only to make the context
  mjModel* copy = nullptr;
  sim::CallMujoco("mj_copyModel", [&copy, m] { copy = mj_copyModel(nullptr, m); });
  copy->vis.global.offwidth = std::max(copy->vis.global.offwidth, width_);
  copy->vis.global.offheight = std::max(copy->vis.global.offheight, height_);
  copy->vis.quality.offsamples = options.multisamples;
  copy->vis.quality.shadowsize = options.shadow_size;
  mjr_defaultContext(&impl.context);
  mjrContext* context = &impl.context;
  try {
    sim::CallMujoco("mjr_makeContext",
                    [copy, context] { mjr_makeContext(copy, context, mjFONTSCALE_100); });
  } catch (...) {
    mj_deleteModel(copy);
    throw;
  }
  mj_deleteModel(copy);
  impl.context_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &impl.context);
  if (impl.context.currentBuffer != mjFB_OFFSCREEN) {
    throw core::InternalError("render: MuJoCo's offscreen framebuffer is not available (" +
                              gl_renderer_ + ")");
  }

  // the abstract scene
  mjv_defaultScene(&impl.scene);
  mjvScene* scene = &impl.scene;
  sim::CallMujoco("mjv_makeScene", [m, scene] { mjv_makeScene(m, scene, kMaxGeoms); });
  impl.scene_made = true;
  impl.scene.flags[mjRND_SHADOW] = options.shadow_size > 0 ? 1 : 0;
  mjv_defaultOption(&impl.option);
  impl.raw.resize(static_cast<std::size_t>(width_) * height_ * 3);
}

Renderer::~Renderer() = default;

void Renderer::Render(mjData* d, std::vector<std::uint8_t>* rgb) {
  Impl& impl = *impl_;
  impl.MakeCurrent(width_, height_);
  const mjrRect viewport = {0, 0, width_, height_};
  const mjModel* m = impl.m;
  mjvScene* scene = &impl.scene;
  mjvCamera* camera = &impl.camera;
  const mjvOption* option = &impl.option;
  mjrContext* context = &impl.context;
  unsigned char* raw = impl.raw.data();
  sim::CallMujoco("render", [=] {
    mjv_updateScene(m, d, option, nullptr, camera, mjCAT_ALL, scene);
    mjr_setBuffer(mjFB_OFFSCREEN, context);
    mjr_render(viewport, scene, context);
    mjr_readPixels(raw, nullptr, viewport, context);
  });
  // mjr_readPixels gives the bottom row first: flip
  const std::size_t row = static_cast<std::size_t>(width_) * 3;
  rgb->resize(row * height_);
  for (int y = 0; y < height_; ++y) {
    std::memcpy(rgb->data() + row * y, impl.raw.data() + row * (height_ - 1 - y), row);
  }
}

}  // namespace teleassist::render
