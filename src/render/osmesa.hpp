#pragma once
// OSMesa, loaded when the first renderer is made (internal to render). Linking libOSMesa would
// load it, and LLVM behind it, into every process: about 70 ms of CPU time for the dynamic
// loader's relocations at each start of `teleassist`, sweep workers included, whether or not
// anything is rendered (docs/PERFORMANCE.md, section Sweeps).

#include <GL/osmesa.h>

namespace teleassist::render::internal {

// The OSMesa entry points the renderer calls (the GL ones MuJoCo finds itself, through the
// library loaded here with RTLD_GLOBAL).
struct OsMesa {
  OSMesaContext (*CreateContextExt)(GLenum format, GLint depth, GLint stencil, GLint accum,
                                    OSMesaContext share) = nullptr;
  GLboolean (*MakeCurrent)(OSMesaContext, void* buffer, GLenum type, GLsizei width,
                           GLsizei height) = nullptr;
  OSMesaContext (*GetCurrentContext)() = nullptr;
  void (*DestroyContext)(OSMesaContext) = nullptr;
  const GLubyte* (*GetString)(GLenum name) = nullptr;  // glGetString
};

// The library, loaded on the first call (thread-safe); later calls return the same table.
// @throws core::InternalError naming the library and dlerror() when it cannot be loaded or lacks
//         an entry point.
const OsMesa& LoadOsMesa();

}  // namespace teleassist::render::internal
