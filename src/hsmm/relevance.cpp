#include "teleassist/hsmm/relevance.hpp"

#include <algorithm>
#include <cmath>

namespace teleassist::hsmm {

Eigen::MatrixXd FrameRelevance(const TpHsmm& model) {
  const int K = model.num_states, P = model.num_frames, o = model.input_dim;
  Eigen::MatrixXd w = Eigen::MatrixXd::Constant(K, P, 1.0 / std::max(1, P));
  if (model.output_dim() < 3) return w;
  for (int i = 0; i < K; ++i) {
    // 1 / v_ij, v_ij = tr of the position block of state i's output covariance in frame j
    Eigen::VectorXd inverse(P);
    bool usable = true;
    for (int j = 0; j < P; ++j) {
      const double v = model.sigma[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)]
                           .block(o, o, 3, 3)
                           .trace();
      usable = usable && v > 0.0 && std::isfinite(v);
      inverse(j) = usable ? 1.0 / v : 0.0;
    }
    if (usable) w.row(i) = inverse.transpose() / inverse.sum();
  }
  return w;
}

}  // namespace teleassist::hsmm
