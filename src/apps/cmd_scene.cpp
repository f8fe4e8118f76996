// `teleassist scene compose|check`: builds the workcell MJCF from the stage and the arm URDF, and
// checks a stage (or a composed file) by compiling it with MuJoCo and listing what it contains.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "command.hpp"
#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/robot/workcell.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"

namespace teleassist::apps {
namespace {

struct SceneArgs {
  std::string stage, arm, config, out;
};

std::filesystem::path SourceDir() { return std::filesystem::path(TELEASSIST_SOURCE_DIR); }

robot::ComposeOptions MakeComposeOptions(const SceneArgs& args) {
  robot::ComposeOptions options = robot::ComposeOptions::Defaults(SourceDir());
  if (!args.stage.empty()) options.stage = args.stage;
  if (!args.arm.empty()) options.arm_urdf = args.arm;
  if (!args.config.empty()) {
    const core::ConfigNode root = core::ConfigNode::LoadFile(args.config);
    // the file may be a whole trial config: this command reads its `workcell` section only
    options.workcell = robot::ParseWorkcellOptions(root.Child("workcell"));
  }
  return options;
}

std::string Range(double lo, double hi) {
  return "[" + core::FormatNumber(lo) + ", " + core::FormatNumber(hi) + "]";
}

const char* JointTypeName(int type) {
  switch (type) {
    case mjJNT_FREE:
      return "free";
    case mjJNT_BALL:
      return "ball";
    case mjJNT_SLIDE:
      return "slide";
    case mjJNT_HINGE:
      return "hinge";
    default:
      return "?";
  }
}

std::string Name(const mjModel* m, mjtObj type, int id) {
  const char* name = mj_id2name(m, type, id);
  return name != nullptr ? name : "#" + std::to_string(id);
}

void PrintModel(const mjModel* m, const mjData* d, const std::string& label) {
  std::printf("%s: compiled with MuJoCo %s\n", label.c_str(), mj_versionString());
  std::printf("timestep %s s, integrator %s, nq %d, nv %d, nu %d, neq %d, nexclude %d\n",
              core::FormatNumber(m->opt.timestep).c_str(),
              m->opt.integrator == mjINT_EULER ? "Euler"
              : m->opt.integrator == mjINT_RK4 ? "RK4"
                                               : "implicit",
              m->nq, m->nv, m->nu, m->neq, m->nexclude);
  std::printf("bodies (%d):\n", m->nbody);
  for (int b = 0; b < m->nbody; ++b) {
    std::printf("  %-28s parent %-24s mass %s kg%s\n", Name(m, mjOBJ_BODY, b).c_str(),
                Name(m, mjOBJ_BODY, m->body_parentid[b]).c_str(),
                fmt::format("{:.6g}", m->body_mass[b]).c_str(),
                m->body_mocapid[b] >= 0 ? " (mocap)" : "");
  }
  std::printf("joints (%d):\n", m->njnt);
  for (int j = 0; j < m->njnt; ++j) {
    const int dof = m->jnt_dofadr[j];
    std::printf("  %-28s %-5s range %-36s damping %s armature %s frictionloss %s\n",
                Name(m, mjOBJ_JOINT, j).c_str(), JointTypeName(m->jnt_type[j]),
                m->jnt_limited[j] ? Range(m->jnt_range[2 * j], m->jnt_range[2 * j + 1]).c_str()
                                  : "unlimited",
                core::FormatNumber(m->dof_damping[dof]).c_str(),
                core::FormatNumber(m->dof_armature[dof]).c_str(),
                core::FormatNumber(m->dof_frictionloss[dof]).c_str());
  }
  std::printf("actuators (%d):\n", m->nu);
  for (int u = 0; u < m->nu; ++u) {
    const int target = m->actuator_trnid[2 * u];
    std::printf("  %-28s on %-24s gear %s ctrlrange %s\n", Name(m, mjOBJ_ACTUATOR, u).c_str(),
                Name(m, mjOBJ_JOINT, target).c_str(),
                core::FormatNumber(m->actuator_gear[6 * u]).c_str(),
                m->actuator_ctrllimited[u]
                    ? Range(m->actuator_ctrlrange[2 * u], m->actuator_ctrlrange[2 * u + 1]).c_str()
                    : "unlimited");
  }
  std::printf("sites (%d):", m->nsite);
  for (int s = 0; s < m->nsite; ++s) std::printf(" %s", Name(m, mjOBJ_SITE, s).c_str());
  std::printf("\nequalities (%d):", m->neq);
  for (int e = 0; e < m->neq; ++e) {
    std::printf(" %s (%s)", Name(m, mjOBJ_EQUALITY, e).c_str(),
                m->eq_active[e] ? "active" : "inactive");
  }
  std::printf("\ncameras (%d):", m->ncam);
  for (int c = 0; c < m->ncam; ++c) std::printf(" %s", Name(m, mjOBJ_CAMERA, c).c_str());
  // contacts at the initial configuration: a robot model should start without any
  std::printf("\ncontacts at qpos0: %d\n", d->ncon);
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& contact = d->contact[c];
    std::printf("  %s <-> %s, distance %s m\n", Name(m, mjOBJ_GEOM, contact.geom1).c_str(),
                Name(m, mjOBJ_GEOM, contact.geom2).c_str(),
                core::FormatNumber(contact.dist).c_str());
  }
}

void Compose(const SceneArgs& args) {
  const robot::ComposeOptions options = MakeComposeOptions(args);
  robot::WriteComposed(args.out, options);
  std::printf("wrote %s\n", args.out.c_str());
}

void Check(const SceneArgs& args) {
  const std::filesystem::path stage(args.stage);
  std::string xml;
  std::string label = stage.string();
  // a file that already holds the robot (a composed file) is checked as it is, unless --arm is
  // given
  bool compose = !args.arm.empty();
  if (!compose) {
    xml = core::ReadFile(stage);
    compose = xml.find("<body name=\"torso\"") == std::string::npos;
  }
  if (compose) {
    const robot::ComposeOptions options = MakeComposeOptions(args);
    xml = robot::ComposeWorkcell(options);
    // MuJoCo's line numbers then refer to the composed text, not to the stage
    label += " (composed with " + options.arm_urdf.string() + ")";
  }
  const sim::Model model = sim::Model::FromString(xml, label);
  sim::Data data(model);
  sim::Forward(model.get(), data.get());
  PrintModel(model.get(), data.get(), label);
}

const CommandRegistrar kScene("scene", [](CLI::App& program) {
  CLI::App* scene = program.add_subcommand("scene", "Compose and check the MuJoCo workcell");
  scene->require_subcommand(1);
  auto args = std::make_shared<SceneArgs>();

  CLI::App* compose = scene->add_subcommand(
      "compose", "Insert the torso and both arms (URDF) into a stage and write one MJCF file");
  compose->add_option("--stage", args->stage, "stage MJCF (default: scenes/workcell.xml)");
  compose->add_option("--arm", args->arm, "arm URDF (default: models/baxter/baxter_arm.urdf)");
  compose->add_option("--config", args->config, "YAML file with a `workcell:` section");
  compose->add_option("--out", args->out, "composed MJCF to write")->required();
  compose->callback([args] { Compose(*args); });

  CLI::App* check = scene->add_subcommand(
      "check",
      "Compose (unless the file already holds the robot), compile with MuJoCo and list bodies, "
      "joints, actuators and limits");
  check->add_option("stage", args->stage, "stage or composed MJCF")->required();
  check->add_option("--arm", args->arm, "arm URDF (default: models/baxter/baxter_arm.urdf)");
  check->add_option("--config", args->config, "YAML file with a `workcell:` section");
  check->callback([args] { Check(*args); });
});

}  // namespace
}  // namespace teleassist::apps
