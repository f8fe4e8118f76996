#include "teleassist/hsmm/model_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/error.hpp"
#include "testing.hpp"

namespace teleassist::hsmm {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using teleassist::testing::CompareMatrices;

/// A valid model with K = 3 states, P = 2 frames, D = 4 (D_in = 2), numbers that need all 17
/// significant digits, and a final state (all-zero transition row).
TpHsmm MakeModel() {
  TpHsmm m;
  m.num_states = 3;
  m.num_frames = 2;
  m.dim = 4;
  m.input_dim = 2;
  m.variable_names = {"x", "y", "ox", "oy"};
  std::mt19937 rng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  m.mu.assign(2, std::vector<Eigen::VectorXd>(3));
  m.sigma.assign(2, std::vector<Eigen::MatrixXd>(3));
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 3; ++i) {
      m.mu[j][i] = Eigen::VectorXd::NullaryExpr(4, [&] { return normal(rng); });
      const Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(4, 4, [&] { return normal(rng); });
      const Eigen::MatrixXd S = A * A.transpose() + 0.1 * Eigen::MatrixXd::Identity(4, 4);
      m.sigma[j][i] = 0.5 * (S + S.transpose());  // exactly symmetric
    }
  }
  m.initial = Eigen::Vector3d(1.0, 0.0, 0.0);
  m.mixing = Eigen::Vector3d(1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0);
  m.transition.resize(3, 3);
  m.transition << 0.0, 0.7, 0.3, 0.1, 0.0, 0.9, 0.0, 0.0, 0.0;
  m.duration_mean = Eigen::Vector3d(10.5, 100.0 / 3.0, 7.0);
  m.duration_std = Eigen::Vector3d(2.0, 3.25, 1e-3);
  m.s_max = 60;
  m.dt = 0.1;
  m.training.data_files = {"demos/demo_1.csv", "demos/frames.csv"};
  m.training.seed = 4294967295u;
  m.training.init = "kbins";
  m.training.iterations = 17;
  m.training.log_likelihood = -1234.5678901234567;
  m.training.reg_absolute = 1e-4;
  m.training.reg_relative = 0.01;
  m.training.phase_input = true;
  return m;
}

void ExpectSameModel(const TpHsmm& a, const TpHsmm& b) {
  EXPECT_EQ(a.num_states, b.num_states);
  EXPECT_EQ(a.num_frames, b.num_frames);
  EXPECT_EQ(a.dim, b.dim);
  EXPECT_EQ(a.input_dim, b.input_dim);
  EXPECT_EQ(a.variable_names, b.variable_names);
  ASSERT_EQ(a.mu.size(), b.mu.size());
  for (size_t j = 0; j < a.mu.size(); ++j) {
    ASSERT_EQ(a.mu[j].size(), b.mu[j].size());
    for (size_t i = 0; i < a.mu[j].size(); ++i) {
      EXPECT_TRUE(CompareMatrices(a.mu[j][i], b.mu[j][i], 0.0));
      EXPECT_TRUE(CompareMatrices(a.sigma[j][i], b.sigma[j][i], 0.0));
    }
  }
  EXPECT_TRUE(CompareMatrices(a.initial, b.initial, 0.0));
  EXPECT_TRUE(CompareMatrices(a.mixing, b.mixing, 0.0));
  EXPECT_TRUE(CompareMatrices(a.transition, b.transition, 0.0));
  EXPECT_TRUE(CompareMatrices(a.duration_mean, b.duration_mean, 0.0));
  EXPECT_TRUE(CompareMatrices(a.duration_std, b.duration_std, 0.0));
  EXPECT_EQ(a.s_max, b.s_max);
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_EQ(a.training.data_files, b.training.data_files);
  EXPECT_EQ(a.training.seed, b.training.seed);
  EXPECT_EQ(a.training.init, b.training.init);
  EXPECT_EQ(a.training.iterations, b.training.iterations);
  EXPECT_EQ(a.training.log_likelihood, b.training.log_likelihood);
  // a model that does not name its frames reads back with P unnamed static ones
  ASSERT_EQ(a.frames.empty() ? static_cast<size_t>(a.num_frames) : a.frames.size(),
            b.frames.size());
  for (size_t j = 0; j < a.frames.size(); ++j) {
    EXPECT_EQ(a.frames[j].name, b.frames[j].name);
    EXPECT_EQ(a.frames[j].moving, b.frames[j].moving);
    EXPECT_EQ(a.frames[j].varied, b.frames[j].varied);
  }
  EXPECT_TRUE(CompareMatrices(a.gripper, b.gripper, 0.0));
  EXPECT_EQ(a.training.reg_absolute, b.training.reg_absolute);
  EXPECT_EQ(a.training.reg_relative, b.training.reg_relative);
  EXPECT_EQ(a.training.phase_input, b.training.phase_input);
}

/// The valid model's text with one edit applied.
std::string Corrupt(const std::function<void(Json&)>& edit) {
  Json j = Json::parse(SerializeModel(MakeModel()));
  edit(j);
  return j.dump(2);
}

void ExpectModelError(const std::string& text, const std::string& message) {
  try {
    ParseModel(text, "model.json");
    ADD_FAILURE() << "no exception; expected: " << message;
  } catch (const core::FileFormatError& e) {
    EXPECT_EQ(std::string(e.what()), message);
    EXPECT_EQ(e.code(), core::ExitCode::kDataError);
  }
}

void ExpectCorruptionError(const std::function<void(Json&)>& edit, const std::string& message) {
  ExpectModelError(Corrupt(edit), message);
}

Json Diagonal(std::initializer_list<double> d) {
  Json m = Json::array();
  int r = 0;
  for (double v : d) {
    Json row = Json::array();
    for (size_t c = 0; c < d.size(); ++c) row.push_back(static_cast<int>(c) == r ? v : 0.0);
    m.push_back(row);
    ++r;
  }
  return m;
}

// ------------------------------------------------------------------------------------------------
// round trip

TEST(ModelFileTest, RoundTripIsExactAndTextIsStable) {
  const TpHsmm m = MakeModel();
  ASSERT_FALSE(FindModelProblem(m).has_value());
  const std::string text = SerializeModel(m);
  const TpHsmm back = ParseModel(text, "model.json");
  ExpectSameModel(m, back);
  EXPECT_EQ(SerializeModel(back), text);
}

TEST(ModelFileTest, SaveThenLoadThroughAFile) {
  const TpHsmm m = MakeModel();
  const fs::path dir = teleassist::testing::MakeTempDir("model_file");
  SaveModel(dir / "model.json", m);
  const TpHsmm back = LoadModel(dir / "model.json");
  ExpectSameModel(m, back);
  SaveModel(dir / "again.json", back);
  EXPECT_EQ(core::ReadFile(dir / "again.json"), core::ReadFile(dir / "model.json"));
  EXPECT_EQ(back.ParameterCount(), m.ParameterCount());
}

TEST(ModelFileTest, LayoutIsReadable) {
  const std::string text = SerializeModel(MakeModel());
  // header keys first, in the documented order
  EXPECT_EQ(
      text.rfind("{\n  \"format\": \"teleassist-tphsmm\",\n  \"format_version\": 2,\n  \"dims\": "
                 "{\n    \"states\": 3,\n    \"frames\": 2,\n    \"dim\": 4,\n    "
                 "\"input_dim\": 2\n  },\n  \"variables\": [\"x\", \"y\", \"ox\", \"oy\"],\n"
                 "  \"dt\": 0.1,\n  \"s_max\": 60,\n",
                 0),
      0u)
      << text.substr(0, 300);
  // a transition row and a mixing weight on one line each, with round-trip numbers
  EXPECT_NE(text.find("\n    [0.1, 0.0, 0.9],\n"), std::string::npos);
  EXPECT_NE(text.find("\"mixing\": 0.3333333333333333,"), std::string::npos);
  EXPECT_NE(text.find("\"mean_steps\": 33.333333333333336,"), std::string::npos);
  EXPECT_EQ(text.back(), '\n');
}

TEST(ModelFileTest, SerializeRefusesAnInvalidModel) {
  TpHsmm m = MakeModel();
  m.sigma[1][2](0, 0) = std::nan("");
  try {
    SerializeModel(m);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(
        e.what(),
        "SerializeModel(): invalid model at /states/2/frames/1/covariance: not all finite");
  }
  m = MakeModel();
  m.variable_names.clear();
  EXPECT_EQ(FindModelProblem(m)->place, "/variables");
  EXPECT_EQ(FindModelProblem(m)->problem, "has 0 names, expected 4 (dims.dim)");
  const fs::path dir = teleassist::testing::MakeTempDir("model_file_invalid");
  EXPECT_THROW(SaveModel(dir / "m.json", m), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir / "m.json"));
}

// ------------------------------------------------------------------------------------------------
// identity, version, malformed text

TEST(ModelFileErrorTest, WrongOrMissingFormat) {
  ExpectCorruptionError([](Json& j) { j["format"] = "pbdlib-hsmm"; },
                        "model.json:/format: \"pbdlib-hsmm\" is not a teleassist model (expected "
                        "\"teleassist-tphsmm\")");
  ExpectCorruptionError([](Json& j) { j.erase("format"); },
                        "model.json:/: missing key 'format' (a teleassist model file has "
                        "\"format\": \"teleassist-tphsmm\")");
  ExpectCorruptionError([](Json& j) { j["format"] = 1; },
                        "model.json:/format: expected a string, got number 1");
  ExpectModelError("[1, 2]", "model.json:/: expected a JSON object (a teleassist model file)");
}

TEST(ModelFileErrorTest, NewerVersionIsRefusedBeforeAnythingElse) {
  // a newer file may have new keys: the version message wins over 'unknown key'
  ExpectCorruptionError(
      [](Json& j) {
        j["format_version"] = 3;
        j["new_section"] = 1;
      },
      "model.json: format_version 3 is newer than this teleassist reads (2); upgrade teleassist");
  ExpectCorruptionError([](Json& j) { j["format_version"] = 0; },
                        "model.json:/format_version: 0 is out of range 1..2147483647");
  ExpectCorruptionError([](Json& j) { j["format_version"] = "1"; },
                        "model.json:/format_version: expected an integer, got string \"1\"");
  ExpectCorruptionError([](Json& j) { j.erase("format_version"); },
                        "model.json:/: missing key 'format_version'");
}

TEST(ModelFileErrorTest, MalformedJsonSaysLineAndColumn) {
  ExpectModelError("{\n  \"format\": \"teleassist-tphsmm\",\n  \"dims\": }\n",
                   "model.json:3:11: malformed JSON: syntax error while parsing value - unexpected "
                   "'}'; expected '[', '{', or a literal");
  ExpectModelError("",
                   "model.json:1:1: malformed JSON: syntax error while parsing value - "
                   "unexpected end of input; expected '[', '{', or a literal");
  ExpectModelError("{\"a\": [1, 2,]}",
                   "model.json:1:13: malformed JSON: syntax error while parsing value - unexpected "
                   "']'; expected '[', '{', or a literal");
  // a number beyond the range of a double
  ExpectModelError("{\n  \"dt\": 1e999\n}",
                   "model.json:2:9: malformed JSON: number overflow parsing '1e999'");
}

TEST(ModelFileErrorTest, DuplicateKey) {
  std::string text = SerializeModel(MakeModel());
  const std::string needle = "\"mixing\": 0.3333333333333333,";
  const size_t at = text.find(needle, text.find("\"mixing\"") + 1);  // the second state's
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "\"mixing\": 0.5, ");
  ExpectModelError(text, "model.json:/states/1: key 'mixing' appears twice");
  ExpectModelError("{\"format\": 1, \"format\": 2}", "model.json:/: key 'format' appears twice");
}

// ------------------------------------------------------------------------------------------------
// keys and types

TEST(ModelFileErrorTest, UnknownKeys) {
  ExpectCorruptionError([](Json& j) { j["comment"] = "hello"; },
                        "model.json:/: unknown key 'comment' (expected one of: format, "
                        "format_version, dims, variables, dt, s_max, task_frames, states, "
                        "transition, training)");
  ExpectCorruptionError([](Json& j) { j["states"][2]["durations"] = 1; },
                        "model.json:/states/2: unknown key 'durations' (expected one of: initial, "
                        "mixing, duration, frames)");
  ExpectCorruptionError([](Json& j) { j["states"][0]["duration"]["mean"] = 1; },
                        "model.json:/states/0/duration: unknown key 'mean' (expected one of: "
                        "mean_steps, std_steps)");
  ExpectCorruptionError([](Json& j) { j["training"]["lr"] = 1; },
                        "model.json:/training: unknown key 'lr' (expected one of: data_files, "
                        "seed, init, iterations, log_likelihood, reg_absolute, reg_relative, "
                        "phase_input)");
}

TEST(ModelFileErrorTest, MissingKeys) {
  ExpectCorruptionError([](Json& j) { j.erase("dims"); }, "model.json:/: missing key 'dims'");
  ExpectCorruptionError([](Json& j) { j["states"][1]["frames"][0].erase("covariance"); },
                        "model.json:/states/1/frames/0: missing key 'covariance'");
  ExpectCorruptionError([](Json& j) { j["training"].erase("seed"); },
                        "model.json:/training: missing key 'seed'");
}

TEST(ModelFileErrorTest, WrongTypes) {
  ExpectCorruptionError([](Json& j) { j["dims"]["states"] = "3"; },
                        "model.json:/dims/states: expected an integer, got string \"3\"");
  ExpectCorruptionError([](Json& j) { j["dims"]["states"] = 2.5; },
                        "model.json:/dims/states: expected an integer, got number 2.5");
  ExpectCorruptionError([](Json& j) { j["states"][0]["initial"] = nullptr; },
                        "model.json:/states/0/initial: expected a number, got null");
  ExpectCorruptionError([](Json& j) { j["states"][1]["frames"][1]["mean"][3] = "nan"; },
                        "model.json:/states/1/frames/1/mean/3: expected a number, got string "
                        "\"nan\"");
  ExpectCorruptionError([](Json& j) { j["training"]["phase_input"] = 1; },
                        "model.json:/training/phase_input: expected true or false, got number 1");
  ExpectCorruptionError([](Json& j) { j["dims"] = Json::array(); },
                        "model.json:/dims: expected an object, got array");
  ExpectCorruptionError([](Json& j) { j["training"]["seed"] = -1; },
                        "model.json:/training/seed: -1 is out of range 0..4294967295");
}

// ------------------------------------------------------------------------------------------------
// sizes

TEST(ModelFileErrorTest, SizesSayExpectedAndGot) {
  ExpectCorruptionError([](Json& j) { j["states"].erase(2); },
                        "model.json:/states: has 2 entries, expected 3 (dims.states)");
  ExpectCorruptionError([](Json& j) { j["states"][2]["frames"].erase(1); },
                        "model.json:/states/2/frames: has 1 entries, expected 2 (dims.frames)");
  ExpectCorruptionError([](Json& j) { j["states"][0]["frames"][1]["mean"].push_back(0.0); },
                        "model.json:/states/0/frames/1/mean: has 5 entries, expected 4 (dims.dim)");
  ExpectCorruptionError(
      [](Json& j) { j["states"][1]["frames"][0]["covariance"][2].erase(0); },
      "model.json:/states/1/frames/0/covariance/2: has 3 entries, expected 4 (dims.dim)");
  ExpectCorruptionError(
      [](Json& j) {
        j["transition"].push_back({0, 0, 0});
      },
      "model.json:/transition: has 4 entries, expected 3 (dims.states)");
  ExpectCorruptionError([](Json& j) { j["variables"].push_back("z"); },
                        "model.json:/variables: has 5 entries, expected 4 (dims.dim)");
  ExpectCorruptionError([](Json& j) { j["dims"]["input_dim"] = 4; },
                        "model.json:/dims/input_dim: 4 is out of range 0..3");
  ExpectCorruptionError([](Json& j) { j["dims"]["frames"] = 0; },
                        "model.json:/dims/frames: 0 is out of range 1..100000");
}

// ------------------------------------------------------------------------------------------------
// invariants

TEST(ModelFileErrorTest, CovarianceSymmetricAndPositiveDefinite) {
  ExpectCorruptionError(
      [](Json& j) {
        Json sigma = Diagonal({1, 2, 3, 4});
        sigma[0][1] = 0.5;
        sigma[1][0] = 0.25;
        j["states"][2]["frames"][1]["covariance"] = sigma;
      },
      "model.json:/states/2/frames/1/covariance: not symmetric (max |Σ − Σᵀ| = 0.25, allowed "
      "1e-09 × max |Σ| = 4e-09)");
  ExpectCorruptionError(
      [](Json& j) {
        j["states"][0]["frames"][0]["covariance"] = Diagonal({1, -2, 3, 4});
      },
      "model.json:/states/0/frames/0/covariance: not positive definite (Cholesky failed; smallest "
      "eigenvalue -2)");
  ExpectCorruptionError(
      [](Json& j) {
        j["states"][0]["frames"][0]["covariance"] = Diagonal({1, 0, 3, 4});
      },
      "model.json:/states/0/frames/0/covariance: not positive definite (Cholesky failed; smallest "
      "eigenvalue 0)");
  // an asymmetry within the relative tolerance is accepted and kept as written
  const std::string text = Corrupt([](Json& j) {
    Json sigma = Diagonal({1, 2, 3, 4});
    sigma[0][1] = 0.5;
    sigma[1][0] = 0.5 + 1e-12;
    j["states"][2]["frames"][1]["covariance"] = sigma;
  });
  EXPECT_EQ(ParseModel(text, "model.json").sigma[1][2](1, 0), 0.5 + 1e-12);
}

TEST(ModelFileErrorTest, TransitionRows) {
  ExpectCorruptionError(
      [](Json& j) {
        j["transition"][0] = {0.0, 0.7, 0.2};
      },
      "model.json:/transition/0: row sums to 0.8999999999999999, expected 1 "
      "(within 1e-06) or all zeros for a final state");
  ExpectCorruptionError(
      [](Json& j) {
        j["transition"][1] = {0.1, 0.2, 0.7};
      },
      "model.json:/transition/1/1: diagonal entry 0.2, must be 0 (an HSMM keeps "
      "self-transitions in the duration model)");
  ExpectCorruptionError(
      [](Json& j) {
        j["transition"][1] = {-0.1, 0.0, 1.1};
      },
      "model.json:/transition/1/0: negative probability -0.1");
  // all-zero rows are final states; a row may be off by the tolerance
  const std::string text = Corrupt([](Json& j) {
    j["transition"][0] = {0.0, 0.0, 0.0};
    j["transition"][1] = {0.1, 0.0, 0.9000005};
  });
  EXPECT_EQ(ParseModel(text, "model.json").transition.row(0).sum(), 0.0);
}

TEST(ModelFileErrorTest, InitialAndMixing) {
  ExpectCorruptionError([](Json& j) { j["states"][0]["initial"] = 0.9; },
                        "model.json:/states: initial probabilities sum to 0.9, expected 1 (within "
                        "1e-06)");
  ExpectCorruptionError(
      [](Json& j) {
        j["states"][1]["mixing"] = -0.2;
        j["states"][2]["mixing"] = 0.8666666666666667;
      },
      "model.json:/states/1/mixing: negative probability -0.2");
  ExpectCorruptionError([](Json& j) { j["states"][2]["mixing"] = 0.5; },
                        "model.json:/states: mixing weights sum to 1.1666666666666665, expected 1 "
                        "(within 1e-06)");
}

TEST(ModelFileErrorTest, DurationsSmaxDtAndTraining) {
  ExpectCorruptionError([](Json& j) { j["states"][1]["duration"]["mean_steps"] = 0.0; },
                        "model.json:/states/1/duration/mean_steps: must be positive, got 0");
  ExpectCorruptionError([](Json& j) { j["states"][2]["duration"]["std_steps"] = -1.5; },
                        "model.json:/states/2/duration/std_steps: must be positive, got -1.5");
  ExpectCorruptionError([](Json& j) { j["s_max"] = 0; },
                        "model.json:/s_max: 0 is out of range 1..2147483647");
  ExpectCorruptionError([](Json& j) { j["dt"] = 0.0; },
                        "model.json:/dt: must be a positive number of seconds, got 0");
  ExpectCorruptionError([](Json& j) { j["training"]["init"] = "random"; },
                        "model.json:/training/init: unknown method 'random' (expected one of: "
                        "kmeans, kbins)");
  ExpectCorruptionError([](Json& j) { j["training"]["reg_absolute"] = -1e-4; },
                        "model.json:/training/reg_absolute: must be >= 0, got -0.0001");
  ExpectCorruptionError([](Json& j) { j["variables"][3] = "x"; },
                        "model.json:/variables/3: name 'x' appears twice");
  ExpectCorruptionError([](Json& j) { j["variables"][0] = ""; },
                        "model.json:/variables/0: empty name");
}

TEST(ModelFileErrorTest, MissingFileIsMissingInput) {
  const fs::path dir = teleassist::testing::MakeTempDir("model_file_missing");
  try {
    LoadModel(dir / "none.json");
    FAIL();
  } catch (const core::MissingInputError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "none.json").string() + ": no such file");
    EXPECT_EQ(e.code(), core::ExitCode::kNoInput);
  }
}

TEST(ModelFileErrorTest, LoadNamesTheFile) {
  const fs::path dir = teleassist::testing::MakeTempDir("model_file_name");
  core::WriteFileAtomically(dir / "m.json", Corrupt([](Json& j) { j["s_max"] = -3; }));
  try {
    LoadModel(dir / "m.json");
    FAIL();
  } catch (const core::FileFormatError& e) {
    EXPECT_EQ(e.file(), (dir / "m.json").string());
    EXPECT_EQ(e.place(), "/s_max");
    EXPECT_EQ(e.problem(), "-3 is out of range 1..2147483647");
  }
}

}  // namespace

// format 2: the frames' names and kinds, a per-state gripper probability

TpHsmm MakeModelWithFrames() {
  TpHsmm m = MakeModel();
  m.frames = {FrameInfo{"handle_initial", false, true}, FrameInfo{"handle", true, true}};
  m.gripper = Eigen::Vector3d(0.0, 0.75, 1.0 / 3.0);
  return m;
}

TEST(ModelFileTest, FrameNamesKindsAndTheGripperRoundTrip) {
  const TpHsmm m = MakeModelWithFrames();
  const std::string text = SerializeModel(m);
  EXPECT_NE(text.find("\"task_frames\": [\n"), std::string::npos) << text.substr(0, 600);
  EXPECT_NE(text.find("\"gripper\": 0.3333333333333333"), std::string::npos);
  const fs::path dir = teleassist::testing::MakeTempDir("model_file_v2");
  SaveModel(dir / "model.json", m);
  ExpectSameModel(m, LoadModel(dir / "model.json"));
}

TEST(ModelFileTest, AFormat1FileIsReadWithUnnamedStaticFrames) {
  const fs::path dir = teleassist::testing::MakeTempDir("model_file_v1");
  Json j = Json::parse(SerializeModel(MakeModel()));
  j["format_version"] = 1;
  j.erase("task_frames");
  core::WriteFileAtomically(dir / "model.json", j.dump(2));
  const TpHsmm back = LoadModel(dir / "model.json");
  ASSERT_EQ(back.frames.size(), 2u);
  for (const FrameInfo& f : back.frames) {
    EXPECT_EQ(f.name, "");
    EXPECT_FALSE(f.moving);
  }
  EXPECT_EQ(back.gripper.size(), 0);
}

TEST(ModelFileErrorTest, BadFrameInfoAndGripper) {
  const std::string file = SerializeModel(MakeModelWithFrames());
  const auto corrupt = [&](const std::function<void(Json&)>& edit) {
    Json j = Json::parse(file);
    edit(j);
    return j.dump(2);
  };
  ExpectModelError(corrupt([](Json& j) { j["task_frames"].erase(1); }),
                   "model.json:/task_frames: has 1 entries, expected 2 (dims.frames)");
  ExpectModelError(corrupt([](Json& j) { j["task_frames"][1]["name"] = "handle_initial"; }),
                   "model.json:/task_frames/1/name: name 'handle_initial' appears twice");
  ExpectModelError(corrupt([](Json& j) { j["task_frames"][1]["varied"] = false; }),
                   "model.json:/task_frames/1/varied: a moving frame varies");
  ExpectModelError(corrupt([](Json& j) { j["states"][1]["gripper"] = 1.5; }),
                   "model.json:/states/1/gripper: must be a probability in [0, 1], got 1.5");
  ExpectModelError(corrupt([](Json& j) { j["states"][2].erase("gripper"); }),
                   "model.json:/states/2: missing key 'gripper'");
}

}  // namespace teleassist::hsmm
