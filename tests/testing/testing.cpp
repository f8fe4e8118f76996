#include "testing.hpp"

#include <unistd.h>

#include <atomic>
#include <sstream>

namespace teleassist::testing {

::testing::AssertionResult CompareMatrices(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                           const Eigen::Ref<const Eigen::MatrixXd>& b,
                                           double tolerance) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "sizes differ: " << a.rows() << "x" << a.cols()
                                         << " vs " << b.rows() << "x" << b.cols();
  }
  Eigen::Index worst_r = 0, worst_c = 0;
  double worst = 0.0;
  for (Eigen::Index r = 0; r < a.rows(); ++r) {
    for (Eigen::Index c = 0; c < a.cols(); ++c) {
      const double e = std::abs(a(r, c) - b(r, c));
      if (!(e <= worst) || std::isnan(e)) {
        worst = std::isnan(e) ? std::numeric_limits<double>::infinity() : e;
        worst_r = r;
        worst_c = c;
      }
    }
  }
  if (worst <= tolerance) return ::testing::AssertionSuccess();
  std::ostringstream out;
  out.precision(12);
  out << "largest difference " << worst << " > tolerance " << tolerance << " at (" << worst_r
      << ", " << worst_c << ")\nfirst:\n"
      << a << "\nsecond:\n"
      << b;
  return ::testing::AssertionFailure() << out.str();
}

std::filesystem::path SourceDir() { return TELEASSIST_SOURCE_DIR; }

std::filesystem::path ValveDataDir() {
  return std::filesystem::path(TELEASSIST_SHARED_DIR) / "data" / "baxter_valve";
}

std::filesystem::path MakeTempDir(const std::string& label) {
  static std::atomic<int> counter{0};
  std::filesystem::path dir = std::filesystem::temp_directory_path() /
                              ("teleassist_test_" + label + "_" + std::to_string(::getpid()) + "_" +
                               std::to_string(counter++));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace teleassist::testing
