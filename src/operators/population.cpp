// A population of simulated operators: seeded members drawn from the parameter distributions, and
// the `operator.population:` config section (population.hpp).
#include "teleassist/operators/population.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"

namespace teleassist::operators {
namespace {

// SplitMix64 (Steele, Lea & Flood 2014): a 64-bit state advanced by the golden-ratio increment and
// mixed; fully specified here, so every platform draws the same numbers
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t state) : state_(state) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  // [0, 1) from the top 53 bits
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

double Draw(SplitMix64* rng, const Range& r) { return r.lo + (r.hi - r.lo) * rng->Uniform(); }

int DrawInt(SplitMix64* rng, const Range& r) {
  const int lo = static_cast<int>(r.lo), hi = static_cast<int>(r.hi);
  const int n = hi - lo + 1;
  return lo + std::min(n - 1, static_cast<int>(rng->Uniform() * n));
}

struct RangeField {
  const char* key;
  Range PopulationOptions::*range;
  double min;           // smallest allowed lo
  bool strictly_above;  // lo must exceed min (else may equal it)
  bool integer;
};

constexpr RangeField kRanges[] = {
    {"fitts_a_s", &PopulationOptions::fitts_a_s, 0.0, false, false},
    {"fitts_b_s_per_bit", &PopulationOptions::fitts_b_s_per_bit, 0.0, true, false},
    {"reaction_s", &PopulationOptions::reaction_s, 0.0, false, false},
    {"tremor_rms_m", &PopulationOptions::tremor_rms_m, 0.0, false, false},
    {"tremor_frequency_hz", &PopulationOptions::tremor_frequency_hz, 0.0, true, false},
    {"unfollowed_strokes", &PopulationOptions::unfollowed_strokes, 1.0, false, true},
};

// the problem with one range, or empty
std::string RangeProblem(const RangeField& f, const Range& r) {
  if (!std::isfinite(r.lo) || !std::isfinite(r.hi) || r.lo > r.hi) {
    return fmt::format("must be [lo, hi] with lo <= hi, got [{}, {}]", core::FormatNumber(r.lo),
                       core::FormatNumber(r.hi));
  }
  if (f.strictly_above ? !(r.lo > f.min) : !(r.lo >= f.min)) {
    return fmt::format("must lie {} {}, got [{}, {}]", f.strictly_above ? "above" : "at or above",
                       core::FormatNumber(f.min), core::FormatNumber(r.lo),
                       core::FormatNumber(r.hi));
  }
  if (f.integer && (r.lo != std::floor(r.lo) || r.hi != std::floor(r.hi))) {
    return fmt::format("must be whole numbers, got [{}, {}]", core::FormatNumber(r.lo),
                       core::FormatNumber(r.hi));
  }
  return "";
}

std::string SizeProblem(const PopulationOptions& o) {
  if (o.size < 1) return "size must be >= 1, got " + std::to_string(o.size);
  if (o.member < 0 || o.member >= o.size) {
    return fmt::format("member must be in [0, {}), got {}", o.size, o.member);
  }
  return "";
}

}  // namespace

std::string_view FamilyName(Family f) {
  return f == Family::kInsisting ? "insisting" : "accepting";
}

void ValidatePopulationOptions(const PopulationOptions& o) {
  const std::string size = SizeProblem(o);
  if (!size.empty()) throw std::invalid_argument("population: " + size);
  for (const RangeField& f : kRanges) {
    const std::string p = RangeProblem(f, o.*(f.range));
    if (!p.empty()) throw std::invalid_argument(std::string("population: ") + f.key + " " + p);
  }
}

Member DrawMember(const PopulationOptions& o, int member) {
  // one stream per member: the seed's and the member's bits mixed through a first SplitMix64 step
  SplitMix64 mix(o.seed);
  const std::uint64_t key = mix.Next() ^ (0xD1B54A32D192ED03ULL * (static_cast<std::uint64_t>(member) + 1));
  SplitMix64 rng(key);
  Member m;
  m.fitts_a_s = Draw(&rng, o.fitts_a_s);
  m.fitts_b_s_per_bit = Draw(&rng, o.fitts_b_s_per_bit);
  m.reaction_s = Draw(&rng, o.reaction_s);
  m.tremor_rms_m = Draw(&rng, o.tremor_rms_m);
  m.tremor_frequency_hz = Draw(&rng, o.tremor_frequency_hz);
  m.unfollowed_strokes = DrawInt(&rng, o.unfollowed_strokes);
  return m;
}

ScriptedOptions ApplyMember(const PopulationOptions& o, const ScriptedOptions& base) {
  ScriptedOptions s = base;
  if (!o.enabled) return s;
  const Member m = DrawMember(o, o.member);
  s.timing = Timing::kFitts;
  s.fitts.a_s = m.fitts_a_s;
  s.fitts.b_s_per_bit = m.fitts_b_s_per_bit;
  s.reaction_s = m.reaction_s;
  s.imprecision = ImprecisionOptions{};
  s.imprecision.tremor_rms_m = m.tremor_rms_m;
  s.imprecision.tremor_frequency_hz = m.tremor_frequency_hz;
  const bool accepting = o.family == Family::kAccepting;
  s.acceptance = accepting ? Acceptance::kView : Acceptance::kInsist;
  s.adaptation.unfollowed_strokes = accepting ? m.unfollowed_strokes : 0;
  s.failed_state.enabled = true;
  return s;
}

std::string DescribeMember(const PopulationOptions& o) {
  const Member m = DrawMember(o, o.member);
  return fmt::format(
      "member {} of {} (seed {} {}): Fitts a {:.3f} s; b {:.3f} s/bit; reaction {:.3f} s; tremor "
      "{:.0f} um RMS at {:.1f} Hz{}",
      o.member, o.size, o.seed, FamilyName(o.family), m.fitts_a_s, m.fitts_b_s_per_bit,
      m.reaction_s, m.tremor_rms_m * 1e6, m.tremor_frequency_hz,
      o.family == Family::kAccepting
          ? fmt::format("; adapts after {} unfollowed strokes", m.unfollowed_strokes)
          : std::string());
}

PopulationOptions ParsePopulationOptions(const core::ConfigNode& node) {
  PopulationOptions o;
  if (node.IsNull()) return o;
  std::vector<std::string> keys = {"enabled", "seed", "size", "member", "family"};
  for (const RangeField& f : kRanges) keys.emplace_back(f.key);
  node.ExpectKeys(keys);
  o.enabled = node.GetBool("enabled", true);
  if (node.Has("seed")) {
    const int seed = node.GetInt("seed");
    if (seed < 0) node.Child("seed").Fail("must be >= 0, got " + std::to_string(seed));
    o.seed = static_cast<std::uint64_t>(seed);
  }
  o.size = node.GetInt("size", o.size);
  o.member = node.GetInt("member", o.member);
  const std::string size = SizeProblem(o);
  if (!size.empty()) node.Child(o.size < 1 ? "size" : "member").Fail(size.substr(size.find(' ') + 1));
  if (node.Has("family")) {
    const std::string family = node.GetString("family");
    if (family == "accepting") {
      o.family = Family::kAccepting;
    } else if (family == "insisting") {
      o.family = Family::kInsisting;
    } else {
      node.Child("family").Fail("unknown family '" + family +
                                "' (expected one of: accepting, insisting)");
    }
  }
  for (const RangeField& f : kRanges) {
    if (!node.Has(f.key)) continue;
    const Eigen::VectorXd v = node.GetVector(f.key, 2);
    Range& r = o.*(f.range);
    r = {v(0), v(1)};
    const std::string p = RangeProblem(f, r);
    if (!p.empty()) node.Child(f.key).Fail(p);
  }
  return o;
}

void CheckScriptedWithPopulation(const core::ConfigNode& scripted) {
  if (scripted.IsNull()) return;
  const auto refuse = [](const core::ConfigNode& at) {
    at.Fail("is set by operator.population for each member (docs/OPERATOR.md); change the "
            "population's ranges or family instead, or leave the population out");
  };
  for (const char* key : {"timing", "acceptance", "reaction_s", "imprecision"}) {
    if (scripted.Has(key)) refuse(scripted.Child(key));
  }
  const std::pair<const char*, const char*> nested[] = {{"fitts", "a_s"},
                                                        {"fitts", "b_s_per_bit"},
                                                        {"adaptation", "unfollowed_strokes"},
                                                        {"failed_state", "enabled"}};
  for (const auto& [section, key] : nested) {
    if (scripted.Has(section) && !scripted.Child(section).IsNull() &&
        scripted.Child(section).Has(key)) {
      refuse(scripted.Child(section).Child(key));
    }
  }
}

}  // namespace teleassist::operators
