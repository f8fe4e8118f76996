#include "teleassist/sim/handlers.hpp"

#include <mujoco/mujoco.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace teleassist::sim {
namespace {

// one active guard per thread; guards nest through `previous`
struct GuardFrame {
  std::jmp_buf env;
  char* message;
  std::size_t size;
  GuardFrame* previous;
};
thread_local GuardFrame* t_guard = nullptr;

std::atomic<long> g_warning_count{0};
std::mutex g_last_warning_mutex;
std::string g_last_warning;

// MuJoCo fatal error: back to the innermost guard on this thread, or abort.
// No object with a destructor may live in this frame (it is left by longjmp).
void ErrorHandler(const char* text) {
  GuardFrame* guard = t_guard;
  if (guard != nullptr) {
    std::strncpy(guard->message, text, guard->size - 1);
    guard->message[guard->size - 1] = '\0';
    std::longjmp(guard->env, 1);
  }
  std::fprintf(stderr,
               "MuJoCo fatal error outside a guarded call (a bug: wrap the call in "
               "sim::CallMujoco): %s\n",
               text);
  std::fflush(stderr);
  std::abort();
}

void WarningHandler(const char* text) { internal::RecordWarning(text); }

}  // namespace

void InstallHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = &ErrorHandler;
    mju_user_warning = &WarningHandler;
  });
}

long WarningCount() { return g_warning_count.load(); }

std::string LastWarning() {
  std::lock_guard<std::mutex> lock(g_last_warning_mutex);
  return g_last_warning;
}

namespace internal {

bool CallWithErrorGuard(GuardedFunction fn, void* context, char* message, std::size_t size) {
  GuardFrame frame;
  frame.message = message;
  frame.size = size;
  frame.previous = t_guard;
  message[0] = '\0';
  t_guard = &frame;
  if (setjmp(frame.env) == 0) {
    fn(context);
    t_guard = frame.previous;
    return true;
  }
  // reached through longjmp from ErrorHandler
  t_guard = frame.previous;
  return false;
}

void RecordWarning(const std::string& text) {
  g_warning_count.fetch_add(1);
  {
    std::lock_guard<std::mutex> lock(g_last_warning_mutex);
    g_last_warning = text;
  }
  spdlog::warn("MuJoCo: {}", text);
}

}  // namespace internal
}  // namespace teleassist::sim
