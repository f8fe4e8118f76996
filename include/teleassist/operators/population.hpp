#pragma once
/// @file
/// A population of simulated operators (issue 20; docs/OPERATOR.md): N people of one behaviour
/// family whose skill parameters are drawn, member by member, from distributions grounded in
/// published human data. Member i of a population depends only on the population's seed, i and the
/// ranges, not on N, so one member can be rerun alone (`operator.population.member: i`).
///
/// Each parameter is uniform on its range [lo, hi] (an integer one on {lo, ..., hi}); the draws use
/// their own SplitMix64 stream (Steele, Lea & Flood 2014) seeded from (seed, member), and map its
/// 64-bit outputs to [0, 1) by their top 53 bits, so the same seed and member give the same person
/// on every platform.
///
/// The family fixes the behaviour; the member's draws fix the skill:
///   accepting — acceptance view, adaptation after the member's unfollowed strokes;
///   insisting — acceptance insist, no adaptation (today's operator's acceptance, with the skill);
/// both with Fitts timing (a, b), the member's reaction time and tremor, and a failed state.

#include <cstdint>
#include <string>
#include <string_view>

#include "teleassist/operators/scripted_operator.hpp"

namespace teleassist::core {
class ConfigNode;
}

namespace teleassist::operators {

enum class Family : int { kAccepting = 0, kInsisting = 1 };
std::string_view FamilyName(Family f);  ///< "accepting", "insisting"

struct Range {
  double lo = 0.0, hi = 0.0;
};

struct PopulationOptions {
  bool enabled = false;
  std::uint64_t seed = 1;
  int size = 20;    ///< members 0 … size − 1
  int member = 0;   ///< the one this trial runs
  Family family = Family::kAccepting;
  // the distributions (docs/OPERATOR.md: each range and its source)
  Range fitts_a_s{0.22, 0.70};          ///< Fitts intercept a (s)
  Range fitts_b_s_per_bit{0.29, 0.41};  ///< Fitts slope b (s/bit)
  Range reaction_s{0.19, 0.25};         ///< simple visual reaction time (s)
  Range tremor_rms_m{50e-6, 200e-6};    ///< physiological tremor, RMS displacement (m)
  Range tremor_frequency_hz{8.0, 12.0};
  Range unfollowed_strokes{1, 3};  ///< accepting family: adapts after this many (integer)
};

/// One member's draws.
struct Member {
  double fitts_a_s = 0.0, fitts_b_s_per_bit = 0.0, reaction_s = 0.0;
  double tremor_rms_m = 0.0, tremor_frequency_hz = 0.0;
  int unfollowed_strokes = 0;
};

/// @throws std::invalid_argument naming the field: size < 1, member outside [0, size), a range
/// with lo > hi or outside its parameter's domain (times, widths and tremor >= 0, b and frequency
/// > 0, unfollowed strokes integers >= 1).
void ValidatePopulationOptions(const PopulationOptions& options);

/// Member `member` of the population (size is not used: any member index >= 0 has its draws).
/// Draw order: a, b, reaction, tremor RMS, tremor frequency, unfollowed strokes.
Member DrawMember(const PopulationOptions& options, int member);

/// The scripted operator of `options.member`: `base` (perception, approach distance, widths,
/// settle, corrections, grasp timeout, relearn factor, retries, schedule …) with the family's
/// behaviour and the member's skill: timing fitts, fitts.a_s / b_s_per_bit, reaction_s,
/// imprecision (tremor drawn, scatter from the widths, no speed variation), acceptance,
/// adaptation.unfollowed_strokes, failed_state.enabled. Applying it twice gives the same options.
ScriptedOptions ApplyMember(const PopulationOptions& options, const ScriptedOptions& base);

/// What the member is, for logs: "member 3 of 20 (seed 7 accepting): Fitts a 0.410 s; b 0.330 s/bit; …" (no commas: an
/// events.csv detail).
std::string DescribeMember(const PopulationOptions& options);

/// Reads an `operator.population:` section: {enabled (default true when the section is given),
/// seed, size, member, family, and any range as [lo, hi]: fitts_a_s, fitts_b_s_per_bit,
/// reaction_s, tremor_rms_m, tremor_frequency_hz, unfollowed_strokes}. Unknown keys and bad
/// values are ConfigErrors naming file:line:col.
PopulationOptions ParsePopulationOptions(const core::ConfigNode& node);

/// The keys of a `scripted:` section that the population sets for each member (timing, acceptance,
/// reaction_s, imprecision, fitts.a_s, fitts.b_s_per_bit, adaptation.unfollowed_strokes,
/// failed_state.enabled) must not be given beside an enabled population (the resolved config
/// leaves them out). @throws core::ConfigError at the first one given.
void CheckScriptedWithPopulation(const core::ConfigNode& scripted);

}  // namespace teleassist::operators
