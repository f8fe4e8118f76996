teleassist_add_module(render
  SOURCES image.cpp renderer.cpp video_writer.cpp
  PUBLIC teleassist::sim
  PRIVATE ${OSMESA_LIBRARY} ${LODEPNG_LIBRARY})
target_include_directories(teleassist_render PRIVATE ${OSMESA_INCLUDE_DIR} ${LODEPNG_INCLUDE_DIR})
