#include "sample_lanes.hpp"

#include <cstdint>

namespace teleassist::hsmm::detail {

void SampleColumns::Resize(int dim, Eigen::Index samples) {
  constexpr Eigen::Index kAlign = 64 / sizeof(double);  // doubles per 64 bytes
  static_assert(kAlign % kLanes == 0);
  samples_ = samples;
  dim_ = dim;
  stride_ = (samples + kAlign - 1) / kAlign * kAlign;
  const auto needed = static_cast<size_t>(stride_ * dim + kAlign);
  if (data_.size() < needed) data_.assign(needed, 0.0);
  const auto address = reinterpret_cast<std::uintptr_t>(data_.data());
  offset_ = static_cast<Eigen::Index>((64 - address % 64) % 64 / sizeof(double));
}

void SampleColumns::Assign(const Eigen::Ref<const Eigen::MatrixXd>& x) {
  Resize(static_cast<int>(x.rows()), x.cols());
  for (int c = 0; c < dim_; ++c) {
    double* const out = column(c);
    for (Eigen::Index n = 0; n < samples_; ++n) out[n] = x(c, n);
    for (Eigen::Index n = samples_; n < stride_; ++n) out[n] = 0.0;
  }
}

}  // namespace teleassist::hsmm::detail
