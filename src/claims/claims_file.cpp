// The claims file (claims.hpp): read and checked before anything runs.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "teleassist/claims/claims.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/error.hpp"

namespace teleassist::claims {
namespace {

namespace fs = std::filesystem;

struct BoundKey {
  const char* key;
  Bound bound;
};
constexpr BoundKey kBounds[] = {
    {"below", Bound::kBelow},        {"above", Bound::kAbove},
    {"not_below", Bound::kNotBelow}, {"not_above", Bound::kNotAbove},
    {"contains", Bound::kContains},  {"below_row", Bound::kBelowRow},
    {"above_row", Bound::kAboveRow},
};

std::string TableKind(const std::string& table) {
  return table.rfind("sweep:", 0) == 0 ? "sweep" : table;
}

RowSelection ParseWhere(const core::ConfigNode& node) {
  if (!node.IsMap() || node.Keys().empty())
    node.Fail("expected a map of column: value that selects one row");
  RowSelection row;
  row.place = node.Place();
  row.key = node.path();
  for (const std::string& column : node.Keys()) {
    const core::ConfigNode v = node.Child(column);
    row.where.emplace_back(column, v.AsString());
  }
  return row;
}

void ParseBound(const core::ConfigNode& node, Claim* c) {
  int found = 0;
  for (const BoundKey& b : kBounds) {
    if (!node.Has(b.key)) continue;
    ++found;
    c->bound = b.bound;
    if (b.bound == Bound::kBelowRow || b.bound == Bound::kAboveRow) {
      const core::ConfigNode other = node.Child(b.key);
      other.ExpectKeys({"where"});
      c->other = ParseWhere(other.Child("where"));
    } else {
      c->value = node.GetDouble(b.key);
      if (!std::isfinite(c->value)) node.Child(b.key).Fail("the bound must be a finite number");
    }
  }
  if (found != 1) {
    node.Fail(
        fmt::format("needs exactly one bound (below, above, not_below, not_above, "
                    "contains, below_row, above_row), has {}",
                    found));
  }
}

Claim ParseClaim(const core::ConfigNode& node) {
  node.ExpectKeys({"id", "says", "doc", "table", "where", "statistic", "below", "above",
                   "not_below", "not_above", "contains", "below_row", "above_row", "plans"});
  Claim c;
  c.id = node.GetString("id");
  if (c.id.empty() || c.id.find_first_of(" ,\t") != std::string::npos)
    node.Child("id").Fail("an id must be non-empty, without spaces or commas");
  c.says = node.GetString("says");
  c.doc = node.GetString("doc", "");
  c.table = node.GetString("table");
  const std::string kind = TableKind(c.table);
  if (kind != "table1" && kind != "table2" && kind != "sweep")
    node.Child("table").Fail("expected table1, table2 or sweep:<name>, got '" + c.table + "'");
  c.row = ParseWhere(node.Child("where"));
  c.statistic = node.GetString("statistic");
  const std::vector<StatisticColumns>& known = Statistics(kind);
  if (std::none_of(known.begin(), known.end(),
                   [&](const StatisticColumns& s) { return s.name == c.statistic; })) {
    std::vector<std::string> names;
    for (const StatisticColumns& s : known) names.push_back(s.name);
    node.Child("statistic")
        .Fail(fmt::format("unknown statistic '{}' of {} (known: {})", c.statistic, kind,
                          fmt::join(names, ", ")));
  }
  ParseBound(node, &c);
  if (node.Has("plans")) {
    c.plans.clear();
    for (const core::ConfigNode& e : node.Child("plans").Elements()) {
      const std::string p = e.AsString();
      if (p != "quick" && p != "full") e.Fail("expected quick or full, got '" + p + "'");
      if (std::find(c.plans.begin(), c.plans.end(), p) != c.plans.end()) e.Fail("listed twice");
      c.plans.push_back(p);
    }
    if (c.plans.empty()) node.Child("plans").Fail("lists no plan");
  }
  return c;
}

ClaimSweep ParseSweep(const core::ConfigNode& node, const fs::path& base) {
  node.ExpectKeys({"name", "file", "replicate_keys"});
  ClaimSweep s;
  s.name = node.GetString("name");
  if (s.name.empty() || s.name.find_first_of("/ ") != std::string::npos)
    node.Child("name").Fail("a sweep name must be non-empty, without '/' or spaces");
  const fs::path file(node.GetString("file"));
  s.file = file.is_absolute() ? file : (base / file).lexically_normal();
  if (!fs::exists(s.file)) node.Child("file").Fail("no such file: " + s.file.string());
  if (node.Has("replicate_keys")) {
    for (const core::ConfigNode& e : node.Child("replicate_keys").Elements())
      s.replicate_keys.push_back(e.AsString());
  }
  return s;
}

}  // namespace

ClaimsFile LoadClaims(const fs::path& file) {
  const core::ConfigNode root = core::ConfigNode::LoadFile(file);
  root.ExpectKeys({"sweeps", "claims"});
  ClaimsFile out;
  out.file = file;
  std::set<std::string> sweep_names, ids;
  if (root.Has("sweeps")) {
    for (const core::ConfigNode& e : root.Child("sweeps").Elements()) {
      out.sweeps.push_back(ParseSweep(e, file.parent_path()));
      if (!sweep_names.insert(out.sweeps.back().name).second)
        e.Child("name").Fail("sweep '" + out.sweeps.back().name + "' is listed twice");
    }
  }
  const std::vector<core::ConfigNode> claims = root.Child("claims").Elements();
  if (claims.empty()) root.Child("claims").Fail("lists no claim");
  for (const core::ConfigNode& e : claims) {
    Claim c = ParseClaim(e);
    if (!ids.insert(c.id).second) e.Child("id").Fail("claim id '" + c.id + "' is used twice");
    if (TableKind(c.table) == "sweep" && sweep_names.count(c.table.substr(6)) == 0) {
      e.Child("table").Fail("no sweep '" + c.table.substr(6) + "' under sweeps (listed: " +
                            fmt::format("{}", fmt::join(sweep_names, ", ")) + ")");
    }
    out.claims.push_back(std::move(c));
  }
  return out;
}

std::vector<const ClaimSweep*> SweepsFor(const ClaimsFile& claims, const std::string& plan) {
  std::vector<const ClaimSweep*> out;
  for (const ClaimSweep& s : claims.sweeps) {
    const bool used = std::any_of(claims.claims.begin(), claims.claims.end(), [&](const Claim& c) {
      return c.table == "sweep:" + s.name &&
             std::find(c.plans.begin(), c.plans.end(), plan) != c.plans.end();
    });
    if (used) out.push_back(&s);
  }
  return out;
}

fs::path SweepDir(const fs::path& results, const std::string& name) {
  return results / "sweeps" / name;
}

}  // namespace teleassist::claims
