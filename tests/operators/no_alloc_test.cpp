// Every operator Step() runs without touching the heap, through whole trials in the test loop
// (strokes, corrections, failed grasps, turns, mode switches, tremor and scatter). This executable
// replaces malloc & co. by forwarders to glibc's implementations that count calls while a flag is
// set (as tests/control/no_alloc_test.cpp), and counts only inside Step().

#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstddef>

#include "remote_loop.hpp"
#include "teleassist/operators/recorded_operator.hpp"
#include "teleassist/operators/scripted_operator.hpp"

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void Count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

extern "C" {
void* malloc(std::size_t size) noexcept {
  Count();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  Count();
  return __libc_calloc(count, size);
}
void* realloc(void* ptr, std::size_t size) noexcept {
  Count();
  return __libc_realloc(ptr, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  Count();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  Count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  Count();
  *out = __libc_memalign(alignment, size);
  return *out != nullptr ? 0 : ENOMEM;
}
}

namespace teleassist::operators {
namespace {

// Wraps an operator and counts the heap allocations of its Step() calls only.
class CountingOperator final : public Operator {
 public:
  explicit CountingOperator(Operator* inner) : inner_(inner) {}
  core::Status Step(const OperatorInput& input, OperatorOutput* output) override {
    g_counting = true;
    const core::Status s = inner_->Step(input, output);
    g_counting = false;
    ++steps_;
    return s;
  }
  const char* PhaseName(int index) const override { return inner_->PhaseName(index); }
  int NumPhases() const override { return inner_->NumPhases(); }
  long steps() const { return steps_; }

 private:
  Operator* inner_;
  long steps_ = 0;
};

TEST(OperatorsNoAllocTest, TheCounterSeesNew) {
  g_allocations = 0;
  g_counting = true;
  int* volatile p = new int(3);
  g_counting = false;
  delete p;
  EXPECT_GE(g_allocations.load(), 1);
}

TEST(OperatorsNoAllocTest, ScriptedStepThroughWholeTrials) {
  for (const teleop::TaskKind task : {teleop::TaskKind::kTarget, teleop::TaskKind::kValve}) {
    ScriptedOptions o;
    o.task = task;
    o.perception.valve_angle_rad = 0.5;                          // failed grasps and re-approaches
    o.perception.target_position = Eigen::Vector3d(0.03, 0, 0);  // failed inserts
    o.imprecision.endpoint_scatter_m = 0.005;                    // corrections
    o.imprecision.endpoint_scatter_rad = 0.02;
    o.imprecision.tremor_rms_m = 0.001;
    o.imprecision.speed_variation = 0.2;
    ModeSwitch a, b;
    a.time_s = 1.0;
    b.after_phase = "approach";
    o.schedule = {a, b};
    ScriptedOperator op;
    op.Reset(o, testloop::StartPose(), 3);
    CountingOperator counting(&op);
    testloop::LoopOptions loop;
    loop.task = task;
    loop.delay_s = 0.3;
    g_allocations = 0;
    const testloop::LoopResult r = testloop::RunLoop(&counting, loop);
    EXPECT_EQ(g_allocations.load(), 0) << "over " << counting.steps() << " steps";
    EXPECT_TRUE(r.success);
    EXPECT_GT(op.failed_attempts(), 0);
  }
}

TEST(OperatorsNoAllocTest, RecordedStep) {
  Recording rec;
  for (int i = 0; i < 50; ++i) {
    rec.t.push_back(0.1 * i);
    core::Pose X;
    X.p = Eigen::Vector3d(0.5 + 0.01 * i, -0.6, 0.1);
    X.q = core::QuatExp(Eigen::Vector3d(0.0, 0.02 * i, 0.0));
    rec.pose.push_back(X);
    rec.gripper.push_back(i > 20);
    rec.mode.push_back(i > 30 ? 1 : 0);
  }
  RecordedOptions o;
  ModeSwitch s;
  s.time_s = 2.0;
  o.schedule = {s};
  RecordedOperator op;
  op.Reset(rec, o);
  CountingOperator counting(&op);
  testloop::LoopOptions loop;
  loop.time_limit_s = 6.0;
  g_allocations = 0;
  const testloop::LoopResult r = testloop::RunLoop(&counting, loop);
  EXPECT_EQ(g_allocations.load(), 0) << "over " << counting.steps() << " steps";
  EXPECT_TRUE(r.done);
}

}  // namespace
}  // namespace teleassist::operators
