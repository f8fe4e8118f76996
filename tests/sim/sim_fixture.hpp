#pragma once
/// @file
/// Test fixture for MuJoCo tests: fails any test that raises a MuJoCo warning it did not announce
/// with ExpectWarnings() (MuJoCo's own test/fixture.h does the same).

#include <gtest/gtest.h>

#include "teleassist/sim/handlers.hpp"

namespace teleassist::testing {

class MujocoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sim::InstallHandlers();
    warnings_at_start_ = sim::WarningCount();
  }
  void TearDown() override {
    EXPECT_EQ(sim::WarningCount() - warnings_at_start_, expected_warnings_)
        << "unexpected MuJoCo warnings; the last one: " << sim::LastWarning();
  }
  /// Announces `n` MuJoCo warnings that the test raises on purpose.
  void ExpectWarnings(long n) { expected_warnings_ += n; }

 private:
  long warnings_at_start_ = 0;
  long expected_warnings_ = 0;
};

}  // namespace teleassist::testing
