#pragma once
/// @file
/// A small fixed-size packet for the delay-line tests (the real packets live in module teleop).

namespace teleassist::delay::testing {

struct TestPacket {
  long seq = -1;        ///< sender's packet number
  double payload[7]{};  ///< a pose-sized payload, seq in every entry
};

inline TestPacket MakePacket(long seq) {
  TestPacket p;
  p.seq = seq;
  for (double& v : p.payload) v = static_cast<double>(seq);
  return p;
}

}  // namespace teleassist::delay::testing
