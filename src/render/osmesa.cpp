// OSMesa loaded on first use (osmesa.hpp).
#include "osmesa.hpp"

#include <dlfcn.h>

#include <string>

#include "teleassist/core/error.hpp"

namespace teleassist::render::internal {
namespace {

// the library's soname, from the one the build found (CMakeLists.txt)
constexpr const char* kLibrary = TELEASSIST_OSMESA_SONAME;

template <class F>
void Resolve(void* library, const char* name, F* f) {
  *f = reinterpret_cast<F>(::dlsym(library, name));
  if (*f == nullptr) {
    throw core::InternalError(std::string("render: ") + kLibrary + " has no " + name);
  }
}

OsMesa Load() {
  // RTLD_GLOBAL: MuJoCo's own GL loader (mjr_makeContext) looks the gl* functions up in the
  // process, as when the library was linked
  void* library = ::dlopen(kLibrary, RTLD_NOW | RTLD_GLOBAL);
  if (library == nullptr) {
    const char* why = ::dlerror();
    throw core::InternalError(std::string("render: cannot load ") + kLibrary + ": " +
                              (why != nullptr ? why : "unknown error"));
  }
  OsMesa api;
  Resolve(library, "OSMesaCreateContextExt", &api.CreateContextExt);
  Resolve(library, "OSMesaMakeCurrent", &api.MakeCurrent);
  Resolve(library, "OSMesaGetCurrentContext", &api.GetCurrentContext);
  Resolve(library, "OSMesaDestroyContext", &api.DestroyContext);
  Resolve(library, "glGetString", &api.GetString);
  return api;  // the library stays loaded for the process's life
}

}  // namespace

const OsMesa& LoadOsMesa() {
  static const OsMesa api = Load();  // a throw leaves it unset: the next call tries again
  return api;
}

}  // namespace teleassist::render::internal
