// The 3D mouse through libspnav (space_mouse.hpp); a no-op without TELEASSIST_HAVE_SPNAV.
#include "teleassist/live/space_mouse.hpp"

#include <algorithm>

#ifdef TELEASSIST_HAVE_SPNAV
#include <spnav.h>
#endif

namespace teleassist::live {
namespace {

// libspnav reports deflections of about ±350 counts at full scale (the SpaceNavigator's range)
constexpr double kFullScaleCounts = 350.0;

[[maybe_unused]] double Axis(int counts) {
  return std::clamp(static_cast<double>(counts) / kFullScaleCounts, -1.0, 1.0);
}

}  // namespace

bool SpaceMouse::Supported() {
#ifdef TELEASSIST_HAVE_SPNAV
  return true;
#else
  return false;
#endif
}

SpaceMouse::~SpaceMouse() {
#ifdef TELEASSIST_HAVE_SPNAV
  if (open_) spnav_close();
#endif
}

bool SpaceMouse::Open() {
#ifdef TELEASSIST_HAVE_SPNAV
  // spnav_open: the daemon's AF_UNIX socket; -1 when spacenavd does not run
  open_ = spnav_open() == 0;
#endif
  return open_;
}

void SpaceMouse::Poll(SpaceMouseInput* input) {
  input->toggle_gripper = input->home = false;
#ifdef TELEASSIST_HAVE_SPNAV
  spnav_event event;
  while (open_ && spnav_poll_event(&event) > 0) {
    if (event.type == SPNAV_EVENT_MOTION) {
      // libspnav's frame: x right, y up, z into the screen (forward); rotations about the same
      translate_ << Axis(event.motion.x), Axis(event.motion.y), Axis(event.motion.z);
      rotate_ << Axis(event.motion.rx), Axis(event.motion.ry), Axis(event.motion.rz);
    } else if (event.type == SPNAV_EVENT_BUTTON && event.button.press) {
      if (event.button.bnum == 0) input->toggle_gripper = true;
      if (event.button.bnum == 1) input->home = true;
    }
  }
#endif
  input->translate = translate_;
  input->rotate = rotate_;
}

}  // namespace teleassist::live
