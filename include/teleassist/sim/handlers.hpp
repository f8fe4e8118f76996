#pragma once
/// @file
/// MuJoCo's process-wide error and warning handlers, and a guard that turns a MuJoCo fatal error
/// inside one call into a C++ exception thrown after that call has returned.
///
/// Why: MuJoCo 2.2.2's default `mju_user_error` prints "Press Enter to exit", calls getchar() and
/// exit(1); its default warning handler appends to MUJOCO_LOG.TXT in the working directory. Neither
/// may happen in a test or a batch run. And a C++ exception must not unwind through MuJoCo's C
/// frames (they hold no unwind tables worth trusting and leave mjData's stack pointer unbalanced).
///
/// The choice made here (the same one as MuJoCo's own Python bindings):
/// - warnings go to spdlog, are counted (WarningCount()) and remembered (LastWarning());
/// - every MuJoCo engine call that can raise a fatal error is made through CallMujoco(), which
///   calls setjmp() immediately before the C call; the error handler copies the message into a
///   thread-local buffer and longjmp()s back over MuJoCo's C frames only (no C++ object with a
///   destructor lives between the setjmp and the handler), and CallMujoco() then throws
///   MujocoError. The mjData involved must be treated as invalid afterwards (reset or re-copy it);
///   sim::Step restores its stack pointer.
/// - a fatal error raised outside any guard (a MuJoCo call this code base did not wrap) prints the
///   message to stderr and calls std::abort(): returning would let MuJoCo continue on corrupt
///   state, and throwing would unwind through C frames. It never waits for input and never exits
///   with a success-looking code.
/// - model loading goes through mj_loadXML's error buffer (its compiler handles its own errors).
///
/// The handlers are global function pointers shared by every thread; the guard is per thread.
/// MuJoCo's XML compiler swaps the global handlers while it compiles, so load models before
/// starting worker threads that step simulations.

#include <cstddef>
#include <string>
#include <type_traits>

#include "teleassist/core/error.hpp"

namespace teleassist::sim {

/// A fatal MuJoCo error raised inside a guarded call (exit code 70): "<call>: <MuJoCo's message>".
class MujocoError : public core::InternalError {
 public:
  explicit MujocoError(const std::string& message) : core::InternalError(message) {}
};

/// Installs the error and warning handlers described above. Idempotent and thread-safe; called by
/// Model::FromFile/FromString and by the Data constructor, so users rarely need to call it.
void InstallHandlers();

/// Number of MuJoCo warnings raised in this process since start-up (all threads).
long WarningCount();

/// Text of the most recent MuJoCo warning (empty when there was none).
std::string LastWarning();

namespace internal {
using GuardedFunction = void (*)(void* context);
/// Calls fn(context) with MuJoCo fatal errors on this thread intercepted. Returns true when the
/// call completed; on a MuJoCo error copies its text into `message` (NUL-terminated, `size`
/// bytes) and returns false. Guards nest.
bool CallWithErrorGuard(GuardedFunction fn, void* context, char* message, std::size_t size);
/// Counts and logs a warning that did not come through MuJoCo's handler (e.g. compiler warnings).
void RecordWarning(const std::string& text);
}  // namespace internal

/// Runs `call()` with MuJoCo fatal errors turned into a MujocoError thrown after it returned.
/// @pre `call` only calls MuJoCo C functions and creates no object with a non-trivial destructor
///      (the error path longjmp()s out of it).
/// @throws MujocoError "<what>: <MuJoCo's message>"
template <class Call>
void CallMujoco(const char* what, Call&& call) {
  using CallType = std::remove_reference_t<Call>;
  char message[1024];
  const bool ok = internal::CallWithErrorGuard(
      [](void* context) { (*static_cast<CallType*>(context))(); },
      const_cast<void*>(static_cast<const void*>(&call)), message, sizeof(message));
  if (!ok) throw MujocoError(std::string(what) + ": " + message);
}

}  // namespace teleassist::sim
