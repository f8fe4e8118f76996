file(GLOB TELEASSIST_HSMM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(REMOVE_ITEM TELEASSIST_HSMM_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/no_alloc_test.cpp)
teleassist_add_test(hsmm_test
  SOURCES ${TELEASSIST_HSMM_TEST_SOURCES}
  LIBS teleassist::hsmm nlohmann_json::nlohmann_json)

# Allocation check of the online pieces (adaptation, emissions, filter, GMR, planner): replaces
# malloc in this executable by a counting forwarder to glibc, which a sanitizer's allocator would
# conflict with.
if(NOT TELEASSIST_SANITIZE)
  teleassist_add_test(hsmm_noalloc_test SOURCES no_alloc_test.cpp LIBS teleassist::hsmm teleassist::malloc_counter)
endif()

# kernels_test.cpp reads the internal kernel headers
target_include_directories(hsmm_test PRIVATE ${PROJECT_SOURCE_DIR}/src/hsmm)
