#include "weighted_moments.hpp"

#include <algorithm>
#include <cmath>

namespace teleassist::hsmm::detail {
namespace {

/// Copies the samples with w > cut into s->y (raw coordinates), their weights into column 0 of
/// s->weights and √w into column 1, each padded with zeros to a whole block. Returns the padded
/// count. A state's samples come in runs (a left-right model holds a state for a stretch of each
/// demonstration), so they are copied run by run.
Eigen::Index Gather(const SampleColumns& x, const Eigen::Ref<const Eigen::VectorXd>& w, double cut,
                    MomentsScratch* s) {
  const int D = x.dim();
  const Eigen::Index N = x.samples();
  s->runs.clear();
  Eigen::Index n = 0;
  for (Eigen::Index k = 0; k < N; ++k) {
    if (!(w(k) > cut)) continue;
    if (s->runs.empty() || s->runs.back().first + s->runs.back().second != k) {
      s->runs.emplace_back(k, 0);
    }
    ++s->runs.back().second;
    ++n;
  }
  const Eigen::Index padded = (n + kLanes - 1) / kLanes * kLanes;
  s->y.Resize(D, n);
  s->weights.Resize(2, n);
  double* const weight = s->weights.column(0);
  double* const root = s->weights.column(1);
  Eigen::Index g = 0;
  for (const auto& [start, length] : s->runs) {
    for (Eigen::Index k = start; k < start + length; ++k, ++g) {
      weight[g] = w(k);
      root[g] = std::sqrt(w(k));
    }
  }
  for (; g < padded; ++g) weight[g] = root[g] = 0.0;
  for (int c = 0; c < D; ++c) {
    const double* const in = x.column(c);
    double* out = s->y.column(c);
    for (const auto& [start, length] : s->runs)
      out = std::copy(in + start, in + start + length, out);
    std::fill(out, s->y.column(c) + padded, 0.0);
  }
  return padded;
}

/// μ_c = Σ w x_c / total, then y_c ← (y_c − μ_c) √w in place (padding stays 0: its √w is 0).
template <int D>
[[gnu::always_inline]] inline void MeanAndCentre(MomentsScratch* s, Eigen::Index padded,
                                                 double total, Eigen::VectorXd* mu) {
  const int dim = D > 0 ? D : s->y.dim();
  mu->resize(dim);
  for (int c = 0; c < dim; ++c) {
    double* const y = s->y.column(c);
    Lanes acc = {0.0, 0.0, 0.0, 0.0}, yv, wv;
    for (Eigen::Index n = 0; n < padded; n += kLanes) {
      LoadLanes(y, n, &yv);
      LoadLanes(s->weights.column(0), n, &wv);
      acc += wv * yv;
    }
    const double m = SumLanes(&acc) / total;
    (*mu)(c) = m;
    for (Eigen::Index n = 0; n < padded; n += kLanes) {
      LoadLanes(y, n, &yv);
      LoadLanes(s->weights.column(1), n, &wv);
      yv = (yv - m) * wv;
      StoreLanes(&yv, y, n);
    }
  }
}

/// The 2 × 2 tile of S at rows r, r + 1 and columns c, c + 1 (c < r), or on the diagonal (c = r)
/// its three entries in the lower triangle. Row r + 1 or column c + 1 past D reads `zero`.
template <bool kDiagonal>
[[gnu::always_inline]] inline void ScatterTile(const MomentsScratch& s, const double* zero, int r,
                                               int c, Eigen::Index padded, Eigen::MatrixXd* S) {
  const int D = s.y.dim();
  const double* const a0 = s.y.column(r);
  const double* const a1 = r + 1 < D ? s.y.column(r + 1) : zero;
  const double* const b0 = s.y.column(c);
  const double* const b1 = c + 1 < D ? s.y.column(c + 1) : zero;
  Lanes s00 = {0.0, 0.0, 0.0, 0.0}, s01 = s00, s10 = s00, s11 = s00, x0, x1, z0, z1;
  for (Eigen::Index n = 0; n < padded; n += kLanes) {
    LoadLanes(a0, n, &x0);
    LoadLanes(a1, n, &x1);
    LoadLanes(b0, n, &z0);
    LoadLanes(b1, n, &z1);
    s00 += x0 * z0;
    s10 += x1 * z0;
    s11 += x1 * z1;
    if constexpr (!kDiagonal) s01 += x0 * z1;
  }
  (*S)(r, c) = SumLanes(&s00);
  if constexpr (!kDiagonal) (*S)(r, c + 1) = SumLanes(&s01);
  if (r + 1 < D) {
    (*S)(r + 1, c) = SumLanes(&s10);
    (*S)(r + 1, c + 1) = SumLanes(&s11);
  }
}

template <int D>
[[gnu::always_inline]] inline void Moments(const SampleColumns& x,
                                           const Eigen::Ref<const Eigen::VectorXd>& w, double cut,
                                           double total, MomentsScratch* s, Eigen::VectorXd* mu,
                                           Eigen::MatrixXd* scatter) {
  const Eigen::Index padded = Gather(x, w, cut, s);
  MeanAndCentre<D>(s, padded, total, mu);
  const int dim = x.dim();
  scatter->resize(dim, dim);
  // an odd D's last row of tiles reads a zero column in place of the missing coordinate
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(dim % 2 == 1 ? padded : 0);
  for (int r = 0; r < dim; r += 2) {
    for (int c = 0; c < r; c += 2) ScatterTile<false>(*s, zero.data(), r, c, padded, scatter);
    ScatterTile<true>(*s, zero.data(), r, r, padded, scatter);
  }
  scatter->triangularView<Eigen::StrictlyUpper>() = scatter->transpose();
}

TELEASSIST_AVX_CLONE void Moments14(const SampleColumns& x,
                                    const Eigen::Ref<const Eigen::VectorXd>& w, double cut,
                                    double total, MomentsScratch* s, Eigen::VectorXd* mu,
                                    Eigen::MatrixXd* scatter) {
  Moments<14>(x, w, cut, total, s, mu, scatter);
}

TELEASSIST_AVX_CLONE void Moments8(const SampleColumns& x,
                                   const Eigen::Ref<const Eigen::VectorXd>& w, double cut,
                                   double total, MomentsScratch* s, Eigen::VectorXd* mu,
                                   Eigen::MatrixXd* scatter) {
  Moments<8>(x, w, cut, total, s, mu, scatter);
}

}  // namespace

void WeightedMoments(const SampleColumns& x, const Eigen::Ref<const Eigen::VectorXd>& w, double cut,
                     double total, MomentsScratch* scratch, Eigen::VectorXd* mu,
                     Eigen::MatrixXd* scatter) {
  switch (x.dim()) {
    case 14:
      return Moments14(x, w, cut, total, scratch, mu, scatter);
    case 8:
      return Moments8(x, w, cut, total, scratch, mu, scatter);
    default:
      return Moments<0>(x, w, cut, total, scratch, mu, scatter);
  }
}

}  // namespace teleassist::hsmm::detail
