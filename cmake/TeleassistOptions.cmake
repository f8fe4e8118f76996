# Compiler options shared by every teleassist target: warnings, sanitizers, Eigen debug switches.
set(TELEASSIST_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. 'address,undefined'")
option(TELEASSIST_EIGEN_NAN_INIT "Initialise every Eigen matrix with NaN (catches reads of unset entries)" OFF)
option(TELEASSIST_WERROR "Treat warnings as errors" OFF)

add_library(teleassist_options INTERFACE)
add_library(teleassist::options ALIAS teleassist_options)
target_compile_options(teleassist_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual
  -Wno-maybe-uninitialized)
if(TELEASSIST_WERROR)
  target_compile_options(teleassist_options INTERFACE -Werror)
endif()
if(TELEASSIST_SANITIZE)
  target_compile_options(teleassist_options INTERFACE -fsanitize=${TELEASSIST_SANITIZE} -fno-omit-frame-pointer)
  target_link_options(teleassist_options INTERFACE -fsanitize=${TELEASSIST_SANITIZE})
endif()
if(TELEASSIST_EIGEN_NAN_INIT)
  target_compile_definitions(teleassist_options INTERFACE EIGEN_INITIALIZE_MATRICES_BY_NAN)
endif()
