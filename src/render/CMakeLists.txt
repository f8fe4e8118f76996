# OSMesa is loaded when the first renderer is made (osmesa.cpp), not linked: linked, it and LLVM
# behind it would be loaded into every process that links render (docs/PERFORMANCE.md).
teleassist_add_module(render
  SOURCES image.cpp osmesa.cpp renderer.cpp video_writer.cpp
  PUBLIC teleassist::sim
  PRIVATE ${LODEPNG_LIBRARY} ${CMAKE_DL_LIBS})
target_include_directories(teleassist_render PRIVATE ${OSMESA_INCLUDE_DIR} ${LODEPNG_INCLUDE_DIR})
target_compile_definitions(teleassist_render PRIVATE
  TELEASSIST_OSMESA_SONAME="${OSMESA_SONAME}")
