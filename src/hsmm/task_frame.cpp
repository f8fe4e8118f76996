#include "teleassist/hsmm/task_frame.hpp"

#include <stdexcept>
#include <string>

namespace teleassist::hsmm {

void MakeTaskFrameInto(const core::Pose& X_WF, int input_dim, TaskFrame* frame) {
  if (input_dim < 0) {
    throw std::invalid_argument("MakeTaskFrame(): input_dim is " + std::to_string(input_dim) +
                                ", expected >= 0");
  }
  const core::Quat4 q = core::QuatNormalized(X_WF.q);
  const int d = input_dim + kPoseDim;
  frame->A.setZero(d, d);
  frame->b.setZero(d);
  // Eq. (1): A = blkdiag(I, R, E), b = [0; p; 0]
  frame->A.topLeftCorner(input_dim, input_dim).setIdentity();
  frame->A.block<3, 3>(input_dim, input_dim) = core::QuatToRotation(q);
  frame->A.block<4, 4>(input_dim + 3, input_dim + 3) = core::QuatLeftMatrix(q);
  frame->b.segment<3>(input_dim) = X_WF.p;
}

TaskFrame MakeTaskFrame(const core::Pose& X_WF, int input_dim) {
  TaskFrame frame;
  MakeTaskFrameInto(X_WF, input_dim, &frame);
  return frame;
}

namespace {

void CheckRows(const TaskFrame& frame, Eigen::Index rows, const char* who) {
  if (rows != frame.dim()) {
    throw std::invalid_argument(std::string(who) + "(): data has " + std::to_string(rows) +
                                " rows, expected D = " + std::to_string(frame.dim()) +
                                " of the frame");
  }
}

}  // namespace

Eigen::MatrixXd ToLocal(const TaskFrame& frame, const Eigen::Ref<const Eigen::MatrixXd>& data) {
  CheckRows(frame, data.rows(), "ToLocal");
  Eigen::MatrixXd centred = data.colwise() - frame.b;
  Eigen::MatrixXd local(data.rows(), data.cols());
  local.noalias() = frame.A.transpose() * centred;  // A⁻¹ = Aᵀ (block-orthonormal)
  return local;
}

Eigen::MatrixXd ToGlobal(const TaskFrame& frame, const Eigen::Ref<const Eigen::MatrixXd>& data) {
  CheckRows(frame, data.rows(), "ToGlobal");
  Eigen::MatrixXd global = frame.A * data;
  global.colwise() += frame.b;
  return global;
}

void MakeQuaternionsContinuous(Eigen::Ref<Eigen::MatrixXd> data, int row,
                               const core::Quat4& reference) {
  if (row < 0 || row + 4 > data.rows()) {
    throw std::invalid_argument("MakeQuaternionsContinuous(): rows " + std::to_string(row) + ".." +
                                std::to_string(row + 3) + " do not fit in " +
                                std::to_string(data.rows()) + " rows");
  }
  core::Quat4 previous = reference;
  for (Eigen::Index c = 0; c < data.cols(); ++c) {
    core::Quat4 q = core::QuatNormalized(data.block<4, 1>(row, c));
    if (previous.squaredNorm() > 0.0) q = core::QuatSameHemisphere(q, previous);
    data.block<4, 1>(row, c) = q;
    previous = q;
  }
}

}  // namespace teleassist::hsmm
