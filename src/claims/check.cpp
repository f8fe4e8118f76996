// Judging claims on the tables (claims.hpp): the statistics a claim can name, the tables read as
// text (RFC 4180 quoting, as `teleassist report` writes), the bounds, and the claims report.
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "teleassist/claims/claims.hpp"
#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"

namespace teleassist::claims {
namespace {

namespace fs = std::filesystem;

// a CSV table of text fields
struct TextTable {
  std::string file;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;  // 1-based line of each row
  int Column(const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
  }
};

// the fields of one record starting at `at`; advances `at` past it and `line` past its lines
std::vector<std::string> Record(const std::string& text, std::size_t* at, int* line,
                                const std::string& file) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  const int first = *line;
  for (std::size_t& i = *at; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++*line;
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c == '\n') {
      ++i;
      ++*line;
      return fields;
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  if (quoted) throw core::FileFormatError(file, std::to_string(first), "unterminated quote");
  ++*line;
  return fields;
}

TextTable ReadTable(const fs::path& path) {
  if (!fs::exists(path)) {
    throw core::MissingInputError(path.string(),
                                  "no such table (did the plan and its sweeps run? `teleassist "
                                  "reproduce --check` runs them)");
  }
  const std::string text = core::ReadFile(path);
  TextTable t;
  t.file = path.string();
  std::size_t at = 0;
  int line = 1;
  if (text.empty()) throw core::FileFormatError(t.file, "1", "empty: no header");
  t.columns = Record(text, &at, &line, t.file);
  while (at < text.size()) {
    const int start = line;
    std::vector<std::string> r = Record(text, &at, &line, t.file);
    if (r.size() == 1 && r[0].empty()) continue;
    if (r.size() != t.columns.size()) {
      throw core::FileFormatError(
          t.file, std::to_string(start),
          fmt::format("{} fields, the header has {}", r.size(), t.columns.size()));
    }
    t.rows.push_back(std::move(r));
    t.lines.push_back(start);
  }
  return t;
}

std::optional<double> Number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

bool Matches(const std::string& field, const std::string& wanted) {
  if (field == wanted) return true;
  const std::optional<double> a = Number(field), b = Number(wanted);
  return a && b && *a == *b;
}

[[noreturn]] void FailAt(const ClaimsFile& f, const RowSelection& s, const std::string& problem) {
  throw core::ConfigError(f.file.string(), s.place, s.key + ": " + problem);
}

std::string WhereText(const RowSelection& s) {
  std::vector<std::string> parts;
  for (const auto& [k, v] : s.where) parts.push_back(k + "=" + v);
  return fmt::format("{}", fmt::join(parts, ", "));
}

std::size_t SelectRow(const ClaimsFile& f, const TextTable& t, const RowSelection& s) {
  std::vector<int> columns;
  for (const auto& [k, v] : s.where) {
    const int c = t.Column(k);
    if (c < 0) {
      FailAt(f, s,
             fmt::format("{} has no column '{}' (columns: {})", t.file, k,
                         fmt::join(t.columns, ", ")));
    }
    columns.push_back(c);
  }
  std::vector<std::size_t> hits;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    bool all = true;
    for (std::size_t i = 0; i < columns.size() && all; ++i)
      all = Matches(t.rows[r][static_cast<std::size_t>(columns[i])], s.where[i].second);
    if (all) hits.push_back(r);
  }
  if (hits.size() != 1) {
    FailAt(f, s,
           fmt::format("{} selects {} rows of {}{}", WhereText(s), hits.size(), t.file,
                       hits.empty() ? " (is it a row of this plan? `plans:` says which plans "
                                      "a claim is for)"
                                    : fmt::format(" (lines {}, …): add a column to tell them apart",
                                                  t.lines[hits[0]])));
  }
  return hits[0];
}

// the statistic and its interval in row r (NaN where the table has none)
struct Interval {
  double value = NAN, lo = NAN, hi = NAN;
};
Interval Read(const TextTable& t, std::size_t r, const StatisticColumns& s) {
  const auto field = [&](const std::string& column) {
    const int c = t.Column(column);
    if (c < 0) {
      throw core::FileFormatError(t.file, "1",
                                  "no column '" + column +
                                      "' (an older table? "
                                      "rerun to rewrite it)");
    }
    return Number(t.rows[r][static_cast<std::size_t>(c)]).value_or(NAN);
  };
  Interval out;
  if (s.value.empty()) {  // success_rate from successes / trials
    const double n = field("trials"), k = field("successes");
    out.value = n > 0 ? k / n : NAN;
  } else {
    out.value = field(s.value);
  }
  out.lo = field(s.lo);
  out.hi = field(s.hi);
  return out;
}

std::string Kind(const std::string& table) {
  return table.rfind("sweep:", 0) == 0 ? "sweep" : table;
}

fs::path TablePath(const fs::path& results, const std::string& table) {
  if (Kind(table) == "sweep") return SweepDir(results, table.substr(6)) / "cells.csv";
  return results / (table + ".csv");
}

void Judge(const Interval& x, const Interval* other, Verdict* v) {
  const Claim& c = v->claim;
  v->value = x.value;
  v->lo = x.lo;
  v->hi = x.hi;
  if (std::isnan(x.lo) || std::isnan(x.hi)) {
    v->reason = std::isnan(x.value) ? "no value" : "no interval (too few observations)";
    return;
  }
  switch (c.bound) {
    case Bound::kBelow:
      v->pass = x.hi < c.value;
      break;
    case Bound::kAbove:
      v->pass = x.lo > c.value;
      break;
    case Bound::kNotBelow:
      v->pass = x.hi >= c.value;
      break;
    case Bound::kNotAbove:
      v->pass = x.lo <= c.value;
      break;
    case Bound::kContains:
      v->pass = x.lo <= c.value && c.value <= x.hi;
      break;
    case Bound::kBelowRow:
    case Bound::kAboveRow:
      v->other_lo = other->lo;
      v->other_hi = other->hi;
      if (std::isnan(other->lo) || std::isnan(other->hi)) {
        v->reason = "the other row has no interval";
        return;
      }
      v->pass = c.bound == Bound::kBelowRow ? x.hi < other->lo : x.lo > other->hi;
      break;
  }
  if (!v->pass) v->reason = "the interval is not where the claim says";
}

std::string BoundText(const Claim& c) {
  switch (c.bound) {
    case Bound::kBelow:
      return fmt::format("below {}", core::FormatNumber(c.value));
    case Bound::kAbove:
      return fmt::format("above {}", core::FormatNumber(c.value));
    case Bound::kNotBelow:
      return fmt::format("not below {}", core::FormatNumber(c.value));
    case Bound::kNotAbove:
      return fmt::format("not above {}", core::FormatNumber(c.value));
    case Bound::kContains:
      return fmt::format("contains {}", core::FormatNumber(c.value));
    case Bound::kBelowRow:
      return "below the row " + WhereText(c.other);
    case Bound::kAboveRow:
      return "above the row " + WhereText(c.other);
  }
  return "";
}

std::string Num(double v) { return std::isnan(v) ? "–" : fmt::format("{:.3g}", v); }

std::string IntervalText(const Verdict& v) {
  std::string s = fmt::format("{} [{}, {}]", Num(v.value), Num(v.lo), Num(v.hi));
  const Bound b = v.claim.bound;
  if (b == Bound::kBelowRow || b == Bound::kAboveRow)
    s += fmt::format(" vs [{}, {}]", Num(v.other_lo), Num(v.other_hi));
  return s;
}

}  // namespace

const std::vector<StatisticColumns>& Statistics(const std::string& kind) {
  static const std::map<std::string, std::vector<StatisticColumns>> known = {
      {"table1",
       {{"ratio_to_dc", "ratio_to_dc", "ratio_lo", "ratio_hi"},
        {"mse_mean_cm2", "mse_mean_cm2", "mse_mean_lo_cm2", "mse_mean_hi_cm2"},
        {"success_rate", "", "success_lo", "success_hi"},
        {"vf_phase_back_mean", "vf_phase_back_mean", "vf_phase_back_lo", "vf_phase_back_hi"}}},
      {"table2",
       {{"ratio_to_dc", "ratio_to_dc", "ratio_lo", "ratio_hi"},
        {"time_mean_s", "time_mean_s", "time_mean_lo_s", "time_mean_hi_s"},
        {"time_median_s", "time_median_s", "time_median_lo_s", "time_median_hi_s"},
        {"success_rate", "", "success_lo", "success_hi"}}},
      {"sweep",
       {{"time_ratio_to_dc", "time_ratio_to_dc", "time_ratio_lo", "time_ratio_hi"},
        {"time_mean_s", "time_mean_s", "time_mean_lo_s", "time_mean_hi_s"},
        {"time_median_s", "time_median_s", "time_median_lo_s", "time_median_hi_s"},
        {"success_rate", "success_rate", "success_lo", "success_hi"},
        {"end_error_mean_m", "end_error_mean_m", "end_error_mean_lo_m", "end_error_mean_hi_m"}}}};
  static const std::vector<StatisticColumns> none;
  const auto it = known.find(kind);
  return it == known.end() ? none : it->second;
}

CheckReport CheckClaims(const ClaimsFile& claims, const fs::path& results,
                        const std::string& plan) {
  CheckReport report;
  report.plan = plan;
  std::map<std::string, TextTable> tables;
  for (const Claim& c : claims.claims) {
    Verdict v;
    v.claim = c;
    v.applies = std::find(c.plans.begin(), c.plans.end(), plan) != c.plans.end();
    if (!v.applies) {
      ++report.skipped;
      report.verdicts.push_back(v);
      continue;
    }
    const fs::path path = TablePath(results, c.table);
    v.source = path.string();
    if (!tables.count(c.table)) tables.emplace(c.table, ReadTable(path));
    const TextTable& t = tables.at(c.table);
    const std::vector<StatisticColumns>& known = Statistics(Kind(c.table));
    const StatisticColumns& s =
        *std::find_if(known.begin(), known.end(),
                      [&](const StatisticColumns& k) { return k.name == c.statistic; });
    const Interval x = Read(t, SelectRow(claims, t, c.row), s);
    std::optional<Interval> other;
    if (c.bound == Bound::kBelowRow || c.bound == Bound::kAboveRow)
      other = Read(t, SelectRow(claims, t, c.other), s);
    Judge(x, other ? &*other : nullptr, &v);
    ++(v.pass ? report.passed : report.failed);
    report.verdicts.push_back(v);
  }
  return report;
}

std::string VerdictLine(const Verdict& v) {
  const Claim& c = v.claim;
  if (!v.applies) return fmt::format("skip {}: not a claim of this plan", c.id);
  return fmt::format("{} {}: {} {} {}{} — {}", v.pass ? "PASS" : "FAIL", c.id, c.statistic,
                     IntervalText(v), BoundText(c), v.pass ? "" : " (" + v.reason + ")", c.says);
}

void WriteClaimsReport(const CheckReport& report, const fs::path& dir) {
  std::ostringstream md, csv;
  md << "# Claims (`teleassist reproduce --check`, " << report.plan << " plan)\n\n"
     << fmt::format(
            "{} passed, {} failed, {} not claims of this plan. Each claim is judged on "
            "the 95 % interval of its statistic.\n\n",
            report.passed, report.failed, report.skipped)
     << "| claim | says | statistic [95 % interval] | bound | verdict | table |\n"
        "|---|---|---|---|---|---|\n";
  csv << "id,verdict,statistic,value,lo,hi,other_lo,other_hi,bound,table\n";
  const auto field = [](double v) { return std::isnan(v) ? std::string() : core::FormatNumber(v); };
  for (const Verdict& v : report.verdicts) {
    const Claim& c = v.claim;
    const std::string verdict = !v.applies ? "skip" : v.pass ? "pass" : "FAIL";
    md << fmt::format("| `{}` | {} | {} {} | {} | {} | {} |\n", c.id, c.says, c.statistic,
                      v.applies ? IntervalText(v) : "", BoundText(c), verdict, c.table);
    std::string bound = BoundText(c);
    std::replace(bound.begin(), bound.end(), ',', ';');
    csv << fmt::format("{},{},{},{},{},{},{},{},{},{}\n", c.id, verdict, c.statistic,
                       v.applies ? field(v.value) : "", v.applies ? field(v.lo) : "",
                       v.applies ? field(v.hi) : "", v.applies ? field(v.other_lo) : "",
                       v.applies ? field(v.other_hi) : "", bound, c.table);
  }
  core::WriteFileAtomically(dir / "claims.md", md.str());
  core::WriteFileAtomically(dir / "claims.csv", csv.str());
}

}  // namespace teleassist::claims
