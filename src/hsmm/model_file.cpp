#include "teleassist/hsmm/model_file.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <vector>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"

namespace teleassist::hsmm {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;
using core::FormatNumber;

const std::vector<std::string> kRootKeys = {"format",  "format_version", "dims",   "variables",
                                            "dt",      "s_max",          "states", "transition",
                                            "training"};
// format 2: the frames' names and kinds at the root, a per-state gripper probability (optional)
const std::vector<std::string> kRootKeys2 = {
    "format", "format_version", "dims",   "variables",  "dt",
    "s_max",  "task_frames",    "states", "transition", "training"};
const std::vector<std::string> kFrameInfoKeys = {"name", "moving", "varied"};
const std::vector<std::string> kDimsKeys = {"states", "frames", "dim", "input_dim"};
const std::vector<std::string> kStateKeys = {"initial", "mixing", "duration", "frames"};
const std::vector<std::string> kStateKeysGripper = {"initial", "mixing", "duration", "gripper",
                                                    "frames"};
const std::vector<std::string> kDurationKeys = {"mean_steps", "std_steps"};
const std::vector<std::string> kGaussianKeys = {"mean", "covariance"};
const std::vector<std::string> kTrainingKeys = {"data_files",   "seed",           "init",
                                                "iterations",   "log_likelihood", "reg_absolute",
                                                "reg_relative", "phase_input"};
const std::vector<std::string> kInitMethods = {"kmeans", "kbins"};

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

std::string StatePlace(int i) { return "/states/" + std::to_string(i); }
std::string GaussianPlace(int i, int j) { return StatePlace(i) + "/frames/" + std::to_string(j); }

// ---------------------------------------------------------------------------------------------
// invariants of the parameters (shared by loading and saving)

std::optional<ModelProblem> Problem(std::string place, std::string problem) {
  return ModelProblem{std::move(place), std::move(problem)};
}

bool AllFinite(const Eigen::Ref<const Eigen::MatrixXd>& m) { return m.allFinite(); }

/// Probabilities: non-negative entries (places from `entry_place`), summing to 1.
std::optional<ModelProblem> CheckDistribution(const Eigen::Ref<const Eigen::VectorXd>& p,
                                              const std::function<std::string(int)>& entry_place,
                                              const std::string& sum_place,
                                              const std::string& what) {
  for (Eigen::Index k = 0; k < p.size(); ++k) {
    if (p(k) < 0.0) {
      return Problem(entry_place(static_cast<int>(k)),
                     "negative probability " + FormatNumber(p(k)));
    }
  }
  const double sum = p.sum();
  if (!(std::abs(sum - 1.0) <= kModelProbabilitySumTolerance)) {
    return Problem(sum_place, what + " sum to " + FormatNumber(sum) + ", expected 1 (within " +
                                  FormatNumber(kModelProbabilitySumTolerance) + ")");
  }
  return std::nullopt;
}

std::optional<ModelProblem> CheckCovariance(const Eigen::MatrixXd& sigma,
                                            const std::string& place) {
  const double scale = sigma.cwiseAbs().maxCoeff();
  const double asymmetry = (sigma - sigma.transpose()).cwiseAbs().maxCoeff();
  if (!(asymmetry <= kModelSymmetryTolerance * scale)) {
    return Problem(place, "not symmetric (max |Σ − Σᵀ| = " + FormatNumber(asymmetry) +
                              ", allowed " + FormatNumber(kModelSymmetryTolerance) +
                              " × max |Σ| = " + FormatNumber(kModelSymmetryTolerance * scale) +
                              ")");
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(sigma);
  if (llt.info() != Eigen::Success) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(sigma, Eigen::EigenvaluesOnly);
    return Problem(place, "not positive definite (Cholesky failed; smallest eigenvalue " +
                              FormatNumber(eigen.eigenvalues().minCoeff()) + ")");
  }
  return std::nullopt;
}

std::optional<ModelProblem> CheckSize(const std::string& place, Eigen::Index rows,
                                      Eigen::Index cols, Eigen::Index expected_rows,
                                      Eigen::Index expected_cols) {
  if (rows == expected_rows && cols == expected_cols) return std::nullopt;
  if (expected_cols == 1) {
    return Problem(place, fmt::format("has {} entries, expected {}", rows, expected_rows));
  }
  return Problem(place,
                 fmt::format("is {}x{}, expected {}x{}", rows, cols, expected_rows, expected_cols));
}

}  // namespace

std::optional<ModelProblem> FindModelProblem(const TpHsmm& m) {
  const int K = m.num_states, P = m.num_frames, D = m.dim;
  // dimensions
  if (K < 1) return Problem("/dims/states", "must be at least 1, got " + std::to_string(K));
  if (P < 1) return Problem("/dims/frames", "must be at least 1, got " + std::to_string(P));
  if (D < 1) return Problem("/dims/dim", "must be at least 1, got " + std::to_string(D));
  if (m.input_dim < 0 || m.input_dim >= D) {
    return Problem("/dims/input_dim", fmt::format("must be in 0..{} (below dims.dim = {}), got {}",
                                                  D - 1, D, m.input_dim));
  }
  if (static_cast<int>(m.variable_names.size()) != D) {
    return Problem("/variables",
                   fmt::format("has {} names, expected {} (dims.dim)", m.variable_names.size(), D));
  }
  std::set<std::string> names;
  for (int d = 0; d < D; ++d) {
    const std::string place = "/variables/" + std::to_string(d);
    if (m.variable_names[d].empty()) return Problem(place, "empty name");
    if (!names.insert(m.variable_names[d]).second) {
      return Problem(place, "name '" + m.variable_names[d] + "' appears twice");
    }
  }
  if (!(std::isfinite(m.dt) && m.dt > 0.0)) {
    return Problem("/dt", "must be a positive number of seconds, got " + FormatNumber(m.dt));
  }
  if (m.s_max < 1) return Problem("/s_max", "must be at least 1, got " + std::to_string(m.s_max));

  // per-state vectors
  const std::pair<const char*, const Eigen::VectorXd*> vectors[] = {
      {"initial", &m.initial},
      {"mixing", &m.mixing},
      {"duration/mean_steps", &m.duration_mean},
      {"duration/std_steps", &m.duration_std}};
  for (const auto& [key, v] : vectors) {
    if (v->size() != K) {
      return Problem("/states", fmt::format("'{}' has {} values, expected {} (dims.states)", key,
                                            v->size(), K));
    }
    for (int i = 0; i < K; ++i) {
      if (!std::isfinite((*v)(i))) return Problem(StatePlace(i) + "/" + key, "not a finite number");
    }
  }
  if (std::optional<ModelProblem> p = CheckDistribution(
          m.initial, [](int i) { return StatePlace(i) + "/initial"; }, "/states",
          "initial probabilities")) {
    return p;
  }
  if (std::optional<ModelProblem> p = CheckDistribution(
          m.mixing, [](int i) { return StatePlace(i) + "/mixing"; }, "/states", "mixing weights")) {
    return p;
  }
  for (int i = 0; i < K; ++i) {
    if (!(m.duration_mean(i) > 0.0)) {
      return Problem(StatePlace(i) + "/duration/mean_steps",
                     "must be positive, got " + FormatNumber(m.duration_mean(i)));
    }
    if (!(m.duration_std(i) > 0.0)) {
      return Problem(StatePlace(i) + "/duration/std_steps",
                     "must be positive, got " + FormatNumber(m.duration_std(i)));
    }
  }

  // Gaussians: mu[j][i], sigma[j][i]
  if (static_cast<int>(m.mu.size()) != P || static_cast<int>(m.sigma.size()) != P) {
    return Problem("/states", fmt::format("means or covariances for {} and {} frames, expected {} "
                                          "(dims.frames)",
                                          m.mu.size(), m.sigma.size(), P));
  }
  for (int j = 0; j < P; ++j) {
    if (static_cast<int>(m.mu[j].size()) != K || static_cast<int>(m.sigma[j].size()) != K) {
      return Problem("/states", fmt::format("frame {} has {} means and {} covariances, expected {} "
                                            "(dims.states)",
                                            j, m.mu[j].size(), m.sigma[j].size(), K));
    }
  }
  for (int i = 0; i < K; ++i) {
    for (int j = 0; j < P; ++j) {
      const std::string place = GaussianPlace(i, j);
      const Eigen::VectorXd& mu = m.mu[j][i];
      const Eigen::MatrixXd& sigma = m.sigma[j][i];
      if (std::optional<ModelProblem> p = CheckSize(place + "/mean", mu.size(), 1, D, 1)) return p;
      if (!AllFinite(mu)) return Problem(place + "/mean", "not all finite");
      if (std::optional<ModelProblem> p =
              CheckSize(place + "/covariance", sigma.rows(), sigma.cols(), D, D)) {
        return p;
      }
      if (!AllFinite(sigma)) return Problem(place + "/covariance", "not all finite");
      if (std::optional<ModelProblem> p = CheckCovariance(sigma, place + "/covariance")) return p;
    }
  }

  // transition: non-negative, zero diagonal, rows summing to 1 or all zero (a final state)
  if (std::optional<ModelProblem> p =
          CheckSize("/transition", m.transition.rows(), m.transition.cols(), K, K)) {
    return p;
  }
  for (int i = 0; i < K; ++i) {
    const std::string row_place = "/transition/" + std::to_string(i);
    for (int k = 0; k < K; ++k) {
      const double a = m.transition(i, k);
      const std::string place = row_place + "/" + std::to_string(k);
      if (!std::isfinite(a)) return Problem(place, "not a finite number");
      if (a < 0.0) return Problem(place, "negative probability " + FormatNumber(a));
      if (i == k && a != 0.0) {
        return Problem(place, "diagonal entry " + FormatNumber(a) +
                                  ", must be 0 (an HSMM keeps self-transitions in the duration "
                                  "model)");
      }
    }
    const double sum = m.transition.row(i).sum();
    if (sum != 0.0 && !(std::abs(sum - 1.0) <= kModelProbabilitySumTolerance)) {
      return Problem(row_place, "row sums to " + FormatNumber(sum) + ", expected 1 (within " +
                                    FormatNumber(kModelProbabilitySumTolerance) +
                                    ") or all zeros for a final state");
    }
  }

  // frames' names and kinds, the gripper
  if (!m.frames.empty()) {
    if (static_cast<int>(m.frames.size()) != P) {
      return Problem("/task_frames",
                     fmt::format("has {} entries, expected {} (dims.frames)", m.frames.size(), P));
    }
    std::set<std::string> frame_names;
    for (int j = 0; j < P; ++j) {
      const FrameInfo& f = m.frames[static_cast<size_t>(j)];
      const std::string place = "/task_frames/" + std::to_string(j);
      if (!f.name.empty() && !frame_names.insert(f.name).second) {
        return Problem(place + "/name", "name '" + f.name + "' appears twice");
      }
      if (f.moving && !f.varied) return Problem(place + "/varied", "a moving frame varies");
    }
  }
  if (m.gripper.size() != 0) {
    if (m.gripper.size() != K) {
      return Problem("/states", fmt::format("gripper probabilities for {} states, expected {}",
                                            m.gripper.size(), K));
    }
    for (int i = 0; i < K; ++i) {
      if (!(m.gripper(i) >= 0.0 && m.gripper(i) <= 1.0)) {
        return Problem(StatePlace(i) + "/gripper",
                       "must be a probability in [0, 1], got " + FormatNumber(m.gripper(i)));
      }
    }
  }

  // training metadata
  const TrainingInfo& t = m.training;
  if (std::find(kInitMethods.begin(), kInitMethods.end(), t.init) == kInitMethods.end()) {
    return Problem("/training/init",
                   "unknown method '" + t.init + "' (expected one of: " + Join(kInitMethods) + ")");
  }
  if (t.iterations < 0) {
    return Problem("/training/iterations", "must be >= 0, got " + std::to_string(t.iterations));
  }
  if (!std::isfinite(t.log_likelihood)) {
    return Problem("/training/log_likelihood", "not a finite number");
  }
  if (!(std::isfinite(t.reg_absolute) && t.reg_absolute >= 0.0)) {
    return Problem("/training/reg_absolute", "must be >= 0, got " + FormatNumber(t.reg_absolute));
  }
  if (!(std::isfinite(t.reg_relative) && t.reg_relative >= 0.0)) {
    return Problem("/training/reg_relative", "must be >= 0, got " + FormatNumber(t.reg_relative));
  }
  return std::nullopt;
}

// -----------------------------------------------------------------------------------------------
// writing

namespace {

OrderedJson VectorJson(const Eigen::Ref<const Eigen::VectorXd>& v) {
  OrderedJson out = OrderedJson::array();
  for (Eigen::Index k = 0; k < v.size(); ++k) out.push_back(v(k));
  return out;
}

OrderedJson MatrixJson(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  OrderedJson out = OrderedJson::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) out.push_back(VectorJson(m.row(r).transpose()));
  return out;
}

bool IsFlat(const OrderedJson& v) {
  return std::all_of(v.begin(), v.end(), [](const OrderedJson& e) { return e.is_primitive(); });
}

std::string Dump(const OrderedJson& v) {
  return v.dump(-1, ' ', /*ensure_ascii=*/false, OrderedJson::error_handler_t::replace);
}

/// Pretty-prints with 2-space indentation, but keeps arrays of numbers or strings on one line, so
/// a covariance reads as a matrix. Numbers use nlohmann's shortest round-trip form.
void Print(const OrderedJson& v, int indent, std::string& out) {
  const std::string pad(static_cast<size_t>(indent) + 2, ' ');
  if (v.is_object() && !v.empty()) {
    out += "{\n";
    size_t n = 0;
    for (auto it = v.begin(); it != v.end(); ++it) {
      out += pad + Dump(it.key()) + ": ";
      Print(it.value(), indent + 2, out);
      out += ++n < v.size() ? ",\n" : "\n";
    }
    out += std::string(static_cast<size_t>(indent), ' ') + "}";
  } else if (v.is_array() && !v.empty() && !IsFlat(v)) {
    out += "[\n";
    size_t n = 0;
    for (const OrderedJson& e : v) {
      out += pad;
      Print(e, indent + 2, out);
      out += ++n < v.size() ? ",\n" : "\n";
    }
    out += std::string(static_cast<size_t>(indent), ' ') + "]";
  } else if (v.is_array() && !v.empty()) {
    out += "[";
    size_t n = 0;
    for (const OrderedJson& e : v) out += Dump(e) + (++n < v.size() ? ", " : "");
    out += "]";
  } else {
    out += Dump(v);
  }
}

}  // namespace

std::string SerializeModel(const TpHsmm& m) {
  if (std::optional<ModelProblem> p = FindModelProblem(m)) {
    throw std::invalid_argument("SerializeModel(): invalid model at " + p->place + ": " +
                                p->problem);
  }
  OrderedJson root;
  root["format"] = kModelFormatName;
  root["format_version"] = kModelFormatVersion;
  root["dims"] = {{"states", m.num_states},
                  {"frames", m.num_frames},
                  {"dim", m.dim},
                  {"input_dim", m.input_dim}};
  root["variables"] = m.variable_names;
  root["dt"] = m.dt;
  root["s_max"] = m.s_max;
  OrderedJson task_frames = OrderedJson::array();
  for (int j = 0; j < m.num_frames; ++j) {
    const FrameInfo f = m.frames.empty() ? FrameInfo{} : m.frames[static_cast<size_t>(j)];
    task_frames.push_back({{"name", f.name}, {"moving", f.moving}, {"varied", f.varied}});
  }
  root["task_frames"] = std::move(task_frames);
  OrderedJson states = OrderedJson::array();
  for (int i = 0; i < m.num_states; ++i) {
    OrderedJson state;
    state["initial"] = m.initial(i);
    state["mixing"] = m.mixing(i);
    state["duration"] = {{"mean_steps", m.duration_mean(i)}, {"std_steps", m.duration_std(i)}};
    if (m.gripper.size() != 0) state["gripper"] = m.gripper(i);
    OrderedJson frames = OrderedJson::array();
    for (int j = 0; j < m.num_frames; ++j) {
      OrderedJson gaussian;
      gaussian["mean"] = VectorJson(m.mu[j][i]);
      gaussian["covariance"] = MatrixJson(m.sigma[j][i]);
      frames.push_back(std::move(gaussian));
    }
    state["frames"] = std::move(frames);
    states.push_back(std::move(state));
  }
  root["states"] = std::move(states);
  root["transition"] = MatrixJson(m.transition);
  const TrainingInfo& t = m.training;
  root["training"] = {{"data_files", t.data_files},
                      {"seed", t.seed},
                      {"init", t.init},
                      {"iterations", t.iterations},
                      {"log_likelihood", t.log_likelihood},
                      {"reg_absolute", t.reg_absolute},
                      {"reg_relative", t.reg_relative},
                      {"phase_input", t.phase_input}};
  std::string out;
  Print(root, 0, out);
  out += "\n";
  return out;
}

void SaveModel(const std::filesystem::path& path, const TpHsmm& model) {
  const std::string text = SerializeModel(model);
  core::WriteFileAtomically(path, text);
}

// -----------------------------------------------------------------------------------------------
// reading

namespace {

/// Reads typed values out of a parsed document, failing with name:/json/pointer: problem.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& place, const std::string& problem) const {
    throw core::FileFormatError(file_, place, problem);
  }

  /// An object with exactly `keys` (all required, nothing else).
  void ExpectObject(const Json& v, const std::string& place,
                    const std::vector<std::string>& keys) const {
    if (!v.is_object()) Fail(PlaceOrRoot(place), "expected an object, got " + Describe(v));
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (std::find(keys.begin(), keys.end(), it.key()) == keys.end()) {
        Fail(PlaceOrRoot(place),
             "unknown key '" + it.key() + "' (expected one of: " + Join(keys) + ")");
      }
    }
    for (const std::string& key : keys) {
      if (!v.contains(key)) Fail(PlaceOrRoot(place), "missing key '" + key + "'");
    }
  }

  double Number(const Json& v, const std::string& place) const {
    if (!v.is_number()) Fail(place, "expected a number, got " + Describe(v));
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail(place, "not a finite number");
    return x;
  }

  std::int64_t Integer(const Json& v, const std::string& place, std::int64_t min,
                       std::int64_t max) const {
    if (!v.is_number_integer()) Fail(place, "expected an integer, got " + Describe(v));
    if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(max)) {
      Fail(place, fmt::format("{} is out of range {}..{}", v.get<std::uint64_t>(), min, max));
    }
    const std::int64_t x = v.get<std::int64_t>();
    if (x < min || x > max) Fail(place, fmt::format("{} is out of range {}..{}", x, min, max));
    return x;
  }

  std::string String(const Json& v, const std::string& place) const {
    if (!v.is_string()) Fail(place, "expected a string, got " + Describe(v));
    return v.get<std::string>();
  }

  bool Bool(const Json& v, const std::string& place) const {
    if (!v.is_boolean()) Fail(place, "expected true or false, got " + Describe(v));
    return v.get<bool>();
  }

  /// An array of `size` elements; `size_name` says where the size comes from.
  void ExpectArray(const Json& v, const std::string& place, size_t size,
                   const std::string& size_name) const {
    if (!v.is_array()) Fail(place, "expected an array, got " + Describe(v));
    if (v.size() != size) {
      Fail(place, fmt::format("has {} entries, expected {} ({})", v.size(), size, size_name));
    }
  }

  Eigen::VectorXd Vector(const Json& v, const std::string& place, int size,
                         const std::string& size_name) const {
    ExpectArray(v, place, static_cast<size_t>(size), size_name);
    Eigen::VectorXd out(size);
    for (int k = 0; k < size; ++k)
      out(k) = Number(v[static_cast<size_t>(k)], place + "/" + std::to_string(k));
    return out;
  }

  Eigen::MatrixXd Matrix(const Json& v, const std::string& place, int rows, int cols,
                         const std::string& size_name) const {
    ExpectArray(v, place, static_cast<size_t>(rows), size_name);
    // every row's size first, so that a lying header cannot make us allocate rows × cols
    for (int r = 0; r < rows; ++r) {
      ExpectArray(v[static_cast<size_t>(r)], place + "/" + std::to_string(r),
                  static_cast<size_t>(cols), size_name);
    }
    Eigen::MatrixXd out(rows, cols);
    for (int r = 0; r < rows; ++r) {
      out.row(r) =
          Vector(v[static_cast<size_t>(r)], place + "/" + std::to_string(r), cols, size_name)
              .transpose();
    }
    return out;
  }

 private:
  static std::string PlaceOrRoot(const std::string& place) { return place.empty() ? "/" : place; }

  static std::string Describe(const Json& v) {
    if (v.is_number() || v.is_boolean()) return std::string(v.type_name()) + " " + v.dump();
    if (v.is_string()) {
      const std::string s = v.get<std::string>();
      return "string \"" + (s.size() > 40 ? s.substr(0, 40) + "..." : s) + "\"";
    }
    return v.type_name();
  }

  std::string file_;
};

/// Tracks the JSON pointer of the parser's position, to refuse duplicate keys (nlohmann keeps the
/// last one silently) with their place.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(std::string file) : file_(std::move(file)) {}

  bool operator()(int /*depth*/, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
        stack_.push_back(Level{true, {}, {}, 0});
        break;
      case Json::parse_event_t::array_start:
        stack_.push_back(Level{false, {}, {}, 0});
        break;
      case Json::parse_event_t::key: {
        Level& top = stack_.back();
        const std::string key = parsed.get<std::string>();
        if (!top.keys.insert(key).second) {
          throw core::FileFormatError(file_, Pointer(stack_.size() - 1),
                                      "key '" + key + "' appears twice");
        }
        top.key = key;
        break;
      }
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        stack_.pop_back();
        if (!stack_.empty() && !stack_.back().is_object) ++stack_.back().index;
        break;
      case Json::parse_event_t::value:
        if (!stack_.empty() && !stack_.back().is_object) ++stack_.back().index;
        break;
    }
    return true;
  }

 private:
  struct Level {
    bool is_object;
    std::set<std::string> keys;
    std::string key;
    int index;
  };

  /// Pointer of the container at stack level `levels` (the levels below it name the path).
  std::string Pointer(size_t levels) const {
    std::string out;
    for (size_t l = 0; l < levels; ++l) {
      out += "/" + (stack_[l].is_object ? stack_[l].key : std::to_string(stack_[l].index));
    }
    return out.empty() ? "/" : out;
  }

  std::string file_;
  std::vector<Level> stack_;
};

/// `line:column` (1-based) of the character at 0-based `index` of `text`.
std::string LineColumn(const std::string& text, size_t index) {
  int line = 1;
  size_t line_start = 0;
  for (size_t k = 0; k < index && k < text.size(); ++k) {
    if (text[k] == '\n') {
      ++line;
      line_start = k + 1;
    }
  }
  return fmt::format("{}:{}", line, index - line_start + 1);
}

/// An nlohmann message without its `[json.exception.x.n] parse error at line l, column c: ` prefix.
std::string StripPrefix(const std::string& message) {
  const size_t column_text = message.find(", column ");
  const size_t colon =
      column_text == std::string::npos ? message.find("] ") : message.find(": ", column_text);
  return colon == std::string::npos ? message : message.substr(colon + 2);
}

/// nlohmann's parse error as `line:column` and its message without the library's prefix.
[[noreturn]] void FailMalformed(const std::string& text, const std::string& file,
                                const Json::parse_error& e) {
  // e.byte is the 1-based index of the last character read (1 for an empty input)
  const size_t byte = static_cast<size_t>(e.byte);
  throw core::FileFormatError(file, LineColumn(text, byte == 0 ? 0 : byte - 1),
                              "malformed JSON: " + StripPrefix(e.what()));
}

/// A number too large for a double (nlohmann gives no position: find the literal in the text).
[[noreturn]] void FailOverflow(const std::string& text, const std::string& file,
                               const Json::out_of_range& e) {
  const std::string message = StripPrefix(e.what());
  const size_t open = message.find('\''), close = message.rfind('\'');
  std::string place;
  if (open != std::string::npos && close > open) {
    const size_t at = text.find(message.substr(open + 1, close - open - 1));
    if (at != std::string::npos) place = LineColumn(text, at);
  }
  throw core::FileFormatError(file, place, "malformed JSON: " + message);
}

}  // namespace

TpHsmm ParseModel(const std::string& text, const std::string& name) {
  Json root;
  try {
    root = Json::parse(text, DuplicateKeyCheck(name));
  } catch (const Json::parse_error& e) {
    FailMalformed(text, name, e);
  } catch (const Json::out_of_range& e) {
    FailOverflow(text, name, e);
  }
  const Reader in(name);
  if (!root.is_object()) in.Fail("/", "expected a JSON object (a teleassist model file)");

  // format and version first, so that a newer file says so rather than failing on a new key
  if (!root.contains("format")) {
    in.Fail("/", std::string("missing key 'format' (a teleassist model file has \"format\": \"") +
                     kModelFormatName + "\")");
  }
  const std::string format = in.String(root["format"], "/format");
  if (format != kModelFormatName) {
    in.Fail("/format",
            "\"" + format + "\" is not a teleassist model (expected \"" + kModelFormatName + "\")");
  }
  if (!root.contains("format_version")) in.Fail("/", "missing key 'format_version'");
  const std::int64_t version =
      in.Integer(root["format_version"], "/format_version", 1, std::numeric_limits<int>::max());
  if (version > kModelFormatVersion) {
    in.Fail("", fmt::format("format_version {} is newer than this teleassist reads ({}); upgrade "
                            "teleassist",
                            version, kModelFormatVersion));
  }
  in.ExpectObject(root, "", version >= 2 ? kRootKeys2 : kRootKeys);

  TpHsmm m;
  const Json& dims = root["dims"];
  in.ExpectObject(dims, "/dims", kDimsKeys);
  constexpr std::int64_t kMaxSize = 100000;  // far beyond any model; guards the allocations below
  m.num_states = static_cast<int>(in.Integer(dims["states"], "/dims/states", 1, kMaxSize));
  m.num_frames = static_cast<int>(in.Integer(dims["frames"], "/dims/frames", 1, kMaxSize));
  m.dim = static_cast<int>(in.Integer(dims["dim"], "/dims/dim", 1, kMaxSize));
  m.input_dim = static_cast<int>(in.Integer(dims["input_dim"], "/dims/input_dim", 0, m.dim - 1));
  const int K = m.num_states, P = m.num_frames, D = m.dim;

  in.ExpectArray(root["variables"], "/variables", static_cast<size_t>(D), "dims.dim");
  for (int d = 0; d < D; ++d) {
    m.variable_names.push_back(
        in.String(root["variables"][static_cast<size_t>(d)], "/variables/" + std::to_string(d)));
  }
  m.dt = in.Number(root["dt"], "/dt");
  m.s_max =
      static_cast<int>(in.Integer(root["s_max"], "/s_max", 1, std::numeric_limits<int>::max()));

  m.frames.assign(static_cast<size_t>(P), FrameInfo{});
  if (version >= 2) {
    const Json& task_frames = root["task_frames"];
    in.ExpectArray(task_frames, "/task_frames", static_cast<size_t>(P), "dims.frames");
    for (int j = 0; j < P; ++j) {
      const std::string place = "/task_frames/" + std::to_string(j);
      const Json& f = task_frames[static_cast<size_t>(j)];
      in.ExpectObject(f, place, kFrameInfoKeys);
      FrameInfo& info = m.frames[static_cast<size_t>(j)];
      info.name = in.String(f["name"], place + "/name");
      info.moving = in.Bool(f["moving"], place + "/moving");
      info.varied = in.Bool(f["varied"], place + "/varied");
    }
  }
  const Json& states = root["states"];
  in.ExpectArray(states, "/states", static_cast<size_t>(K), "dims.states");
  // the gripper probability is in every state or in none
  const bool gripper = version >= 2 && K > 0 && states.is_array() && !states.empty() &&
                       states[0].is_object() && states[0].contains("gripper");
  if (gripper) m.gripper.resize(K);
  m.initial.resize(K);
  m.mixing.resize(K);
  m.duration_mean.resize(K);
  m.duration_std.resize(K);
  m.mu.assign(static_cast<size_t>(P), std::vector<Eigen::VectorXd>(static_cast<size_t>(K)));
  m.sigma.assign(static_cast<size_t>(P), std::vector<Eigen::MatrixXd>(static_cast<size_t>(K)));
  for (int i = 0; i < K; ++i) {
    const std::string place = StatePlace(i);
    const Json& state = states[static_cast<size_t>(i)];
    in.ExpectObject(state, place, gripper ? kStateKeysGripper : kStateKeys);
    if (gripper) m.gripper(i) = in.Number(state["gripper"], place + "/gripper");
    m.initial(i) = in.Number(state["initial"], place + "/initial");
    m.mixing(i) = in.Number(state["mixing"], place + "/mixing");
    const Json& duration = state["duration"];
    in.ExpectObject(duration, place + "/duration", kDurationKeys);
    m.duration_mean(i) = in.Number(duration["mean_steps"], place + "/duration/mean_steps");
    m.duration_std(i) = in.Number(duration["std_steps"], place + "/duration/std_steps");
    const Json& frames = state["frames"];
    in.ExpectArray(frames, place + "/frames", static_cast<size_t>(P), "dims.frames");
    for (int j = 0; j < P; ++j) {
      const std::string gaussian_place = GaussianPlace(i, j);
      const Json& gaussian = frames[static_cast<size_t>(j)];
      in.ExpectObject(gaussian, gaussian_place, kGaussianKeys);
      m.mu[j][i] = in.Vector(gaussian["mean"], gaussian_place + "/mean", D, "dims.dim");
      m.sigma[j][i] =
          in.Matrix(gaussian["covariance"], gaussian_place + "/covariance", D, D, "dims.dim");
    }
  }
  m.transition = in.Matrix(root["transition"], "/transition", K, K, "dims.states");

  const Json& training = root["training"];
  in.ExpectObject(training, "/training", kTrainingKeys);
  TrainingInfo& t = m.training;
  const Json& files = training["data_files"];
  if (!files.is_array()) in.ExpectArray(files, "/training/data_files", 0, "");
  for (size_t k = 0; k < files.size(); ++k) {
    t.data_files.push_back(in.String(files[k], "/training/data_files/" + std::to_string(k)));
  }
  t.seed = static_cast<unsigned>(
      in.Integer(training["seed"], "/training/seed", 0, std::numeric_limits<unsigned>::max()));
  t.init = in.String(training["init"], "/training/init");
  t.iterations = static_cast<int>(in.Integer(training["iterations"], "/training/iterations", 0,
                                             std::numeric_limits<int>::max()));
  t.log_likelihood = in.Number(training["log_likelihood"], "/training/log_likelihood");
  t.reg_absolute = in.Number(training["reg_absolute"], "/training/reg_absolute");
  t.reg_relative = in.Number(training["reg_relative"], "/training/reg_relative");
  t.phase_input = in.Bool(training["phase_input"], "/training/phase_input");

  if (std::optional<ModelProblem> p = FindModelProblem(m)) in.Fail(p->place, p->problem);
  return m;
}

TpHsmm LoadModel(const std::filesystem::path& path) {
  return ParseModel(core::ReadFile(path), path.string());
}

}  // namespace teleassist::hsmm
