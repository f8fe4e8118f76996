#include "whitened_norm.hpp"

#include <algorithm>
#include <vector>

namespace teleassist::hsmm::detail {
namespace {

/// One block of up to four samples: q = Σ_r (Σ_{c ≤ r} m(r, c) y_c)², m_lanes holding m(r, c) for
/// c ≤ r row by row in every lane. D = 0 takes the size from `dim` (loops not unrolled).
template <int D>
[[gnu::always_inline]] inline void BlockNorms(const Lanes* y, const Lanes* m_lanes, int dim,
                                              Lanes* q_out) {
  const int n_dim = D > 0 ? D : dim;
  Lanes q = {0.0, 0.0, 0.0, 0.0};
  int e = 0;
#pragma GCC unroll 16
  for (int r = 0; r < n_dim; ++r) {
    Lanes acc = m_lanes[e++] * y[0];
#pragma GCC unroll 16
    for (int c = 1; c <= r; ++c) acc += m_lanes[e++] * y[c];
    q += acc * acc;
  }
  *q_out = q;
}

template <int D>
[[gnu::always_inline]] inline void Norms(const SampleColumns& x, const Eigen::VectorXd& mu,
                                         const Eigen::MatrixXd& m, double offset, double scale,
                                         double* out, Eigen::Index stride, Lanes* m_lanes,
                                         Lanes* y) {
  const int dim = D > 0 ? D : x.dim();
  int e = 0;
  for (int r = 0; r < dim; ++r) {
    for (int c = 0; c <= r; ++c) m_lanes[e++] = Lanes{0.0, 0.0, 0.0, 0.0} + m(r, c);
  }
  const Eigen::Index N = x.samples();
  for (Eigen::Index n = 0; n < N; n += kLanes) {
    const Eigen::Index count = std::min(kLanes, N - n);
#pragma GCC unroll 16
    for (int c = 0; c < dim; ++c) {
      LoadLanes(x.column(c), n, &y[c]);
      y[c] -= mu(c);
    }
    Lanes q;
    BlockNorms<D>(y, m_lanes, dim, &q);
    const Lanes v = offset + scale * q;
    for (Eigen::Index b = 0; b < count; ++b) out[(n + b) * stride] += v[b];
  }
}

TELEASSIST_AVX_CLONE void Norms14(const SampleColumns& x, const Eigen::VectorXd& mu,
                                  const Eigen::MatrixXd& m, double offset, double scale,
                                  double* out, Eigen::Index stride) {
  Lanes m_lanes[14 * 15 / 2], y[14];
  Norms<14>(x, mu, m, offset, scale, out, stride, m_lanes, y);
}

TELEASSIST_AVX_CLONE void Norms8(const SampleColumns& x, const Eigen::VectorXd& mu,
                                 const Eigen::MatrixXd& m, double offset, double scale, double* out,
                                 Eigen::Index stride) {
  Lanes m_lanes[8 * 9 / 2], y[8];
  Norms<8>(x, mu, m, offset, scale, out, stride, m_lanes, y);
}

void NormsAnySize(const SampleColumns& x, const Eigen::VectorXd& mu, const Eigen::MatrixXd& m,
                  double offset, double scale, double* out, Eigen::Index stride) {
  const Eigen::Index D = x.dim();
  std::vector<Lanes> m_lanes(static_cast<size_t>(D * (D + 1) / 2)), y(static_cast<size_t>(D));
  Norms<0>(x, mu, m, offset, scale, out, stride, m_lanes.data(), y.data());
}

}  // namespace

void AddScaledWhitenedNorms(const SampleColumns& x, const Eigen::VectorXd& mu,
                            const Eigen::MatrixXd& m, double offset, double scale, double* out,
                            Eigen::Index stride) {
  switch (x.dim()) {
    case 14:
      return Norms14(x, mu, m, offset, scale, out, stride);
    case 8:
      return Norms8(x, mu, m, offset, scale, out, stride);
    default:
      return NormsAnySize(x, mu, m, offset, scale, out, stride);
  }
}

}  // namespace teleassist::hsmm::detail
