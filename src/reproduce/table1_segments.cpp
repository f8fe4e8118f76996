// Table I's valve error per segment of the task (reach, grasp, turn, retreat): where in the task a
// mode's path leaves the demonstration's (report.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "report.hpp"
#include "teleassist/operators/gripper_derivation.hpp"
#include "teleassist/operators/recorded_operator.hpp"
#include "teleassist/stats/bootstrap.hpp"

namespace teleassist::reproduce {
namespace {

// the samples' gripper: the demonstration's own column, or derived from its path with frame 1
// the handle and frame 2 the open pose (the real recordings); false without either
bool CloseOpen(const hsmm::Demonstration& c, Eigen::Index* close, Eigen::Index* open) {
  const Eigen::Index n = c.pose.rows();
  if (c.gripper.size() == n && n > 0) {
    Eigen::Index first = -1, last = -1;
    for (Eigen::Index k = 0; k < n; ++k) {
      if (c.gripper(k) < 0.5) continue;
      if (first < 0) first = k;
      last = k;
    }
    if (first < 0) return false;
    *close = first;
    *open = last + 1;
    return true;
  }
  if (c.frames.size() < 2 || n < 2) return false;
  operators::Recording rec;
  rec.source = c.source;
  for (Eigen::Index k = 0; k < n; ++k) {
    rec.t.push_back(c.t(k));
    rec.pose.push_back(core::Pose::FromVector(c.pose.row(k).head<7>().transpose()));
  }
  const operators::DerivedGrip g = operators::DeriveGrip(rec, c.frames[0].p, c.frames[1].p);
  *close = g.close_index;
  *open = g.open_index + 1;
  return true;
}

}  // namespace

std::optional<SegmentBounds> ValveSegments(const hsmm::Demonstration& c, double grasp_half_s) {
  Eigen::Index close = 0, open = 0;
  if (!CloseOpen(c, &close, &open)) return std::nullopt;
  const Eigen::Index n = c.pose.rows();
  const auto at = [&](double time) {
    return static_cast<Eigen::Index>(std::lower_bound(c.t.data(), c.t.data() + n, time) -
                                     c.t.data());
  };
  const Eigen::Index g0 = std::min(close, at(c.t(close) - grasp_half_s));
  const Eigen::Index g1 = std::clamp(at(c.t(close) + grasp_half_s), close, std::min(open, n));
  return SegmentBounds{0, g0, g1, std::min(open, n), n};
}

std::array<double, kSegments> SegmentErrors(const Eigen::MatrixX3d& path,
                                            const Eigen::MatrixX3d& goal, const SegmentBounds& b) {
  std::array<double, kSegments> out;
  const Eigen::Index n = std::min(path.rows(), goal.rows());
  for (int s = 0; s < kSegments; ++s) {
    const Eigen::Index from = std::min(b[s], n), to = std::min(b[s + 1], n);
    out[static_cast<std::size_t>(s)] =
        to > from ? (path.middleRows(from, to - from) - goal.middleRows(from, to - from))
                        .rowwise()
                        .squaredNorm()
                        .mean()
                  : NAN;
  }
  return out;
}

namespace {

// one cell's segment s: the mode's mean over its pairs, and its ratio to DC over the pairs both
// have (paired BCa; 1 for DC itself)
struct SegmentCell {
  stats::SampleSummary mean;
  stats::Estimate ratio;
  std::size_t n = 0;
};

SegmentCell Segment(const PairMap& mode, const PairMap* dc, bool is_dc, int s,
                    stats::BootstrapOptions o) {
  const auto at = [s](const PairResult& r) { return r.segment_cm2[static_cast<std::size_t>(s)]; };
  std::vector<double> all, a, b;
  for (const auto& [pair, r] : mode) {
    if (std::isnan(at(r))) continue;
    all.push_back(at(r));
    if (dc == nullptr) continue;
    const auto other = dc->find(pair);
    if (other == dc->end() || std::isnan(at(other->second))) continue;
    a.push_back(at(r));
    b.push_back(at(other->second));
  }
  SegmentCell cell;
  cell.n = all.size();
  cell.mean = stats::Summarize(all, o);
  if (is_dc) {
    cell.ratio = {1.0, {}};
  } else if (!a.empty()) {
    cell.ratio = stats::PairedRatioOfMeans(a, b, o);
  }
  return cell;
}

}  // namespace

void Table1Segments(const std::string& title, const std::string& table,
                    const std::vector<LearnedModel>& models, const std::vector<std::string>& modes,
                    const ErrorMap& errors, std::uint64_t seed, std::ostream& md,
                    std::ostream& csv) {
  md << "#### " << title << ": error per segment (test set)\n\nMean squared error (cm²) over "
     << "the test pairs in each segment of configuration c's demonstration (reach: until "
     << kGraspHalf_s << " s before the gripper closes; grasp: ±" << kGraspHalf_s
     << " s about it; turn: to the release; retreat: after it), and in brackets the ratio to DC's "
        "over the same pairs with its 95 % paired BCa interval.\n\n| model | mode |";
  for (const char* s : kSegmentNames) md << ' ' << s << " |";
  md << "\n|---|---|---|---|---|---|\n";
  const auto dc = errors.find({"-", "dc", true});
  const PairMap* dc_pairs = dc == errors.end() ? nullptr : &dc->second;
  for (std::size_t mi = 0; mi < models.size(); ++mi) {
    const std::string& name = models[mi].variant.name;
    for (const std::string& mode : modes) {
      if (mode == "dc" && mi > 0) continue;  // direct control uses no model: one row
      const std::string model = mode == "dc" ? "-" : name;
      const auto it = errors.find({model, mode, true});
      if (it == errors.end()) continue;
      md << "| " << model << " | " << mode << " |";
      for (int s = 0; s < kSegments; ++s) {
        stats::BootstrapOptions o;
        o.seed = stats::SeedFor(
            seed, fmt::format("table1_segments/{}/{}/{}/{}", table, model, mode, kSegmentNames[s]));
        const SegmentCell c = Segment(it->second, dc_pairs, mode == "dc", s, o);
        md << ' ' << (c.n == 0 ? "–" : fmt::format("{:.3g}", c.mean.mean.value)) << " ("
           << (std::isnan(c.ratio.value) ? "–" : WithInterval(c.ratio, 2, static_cast<int>(c.n)))
           << ") |";
        csv << fmt::format("{},{},{},{},{},{},{},{},{}\n", table, model, mode, kSegmentNames[s],
                           c.n, Field(c.mean.mean.value), Field(c.ratio.value),
                           Field(c.ratio.ci.lo), Field(c.ratio.ci.hi));
      }
      md << "\n";
    }
  }
  md << "\n";
}

}  // namespace teleassist::reproduce
