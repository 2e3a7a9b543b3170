// workcell robot fk|ik|jacobian|rne|inertia --model NAME ...: the arm model from the command line,
// printed as JSON: positions in mm and angles in degrees unless an option's or key's name says
// otherwise (docs/cli.md#units).
#include <fmt/core.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "exit_status.hpp"
#include "workcell/geometry/units.hpp"
#include "workcell/robot/answers.hpp"
#include "workcell/robot/dynamics.hpp"
#include "workcell/robot/kinematics.hpp"

namespace workcell::cli {

namespace {

using nlohmann::json;
using robot::Joints;

struct RobotOptions {
  std::string model;
  std::vector<double> q_deg, q_rad;
  std::vector<double> qd, qdd;
  std::vector<double> position, rpy_deg;
  std::string config;
  double gravity = 9.81;
  double payload = 0.0;
  bool no_motor = false;
  bool no_friction = false;
};

// Each number finite and within ±`limit`: far beyond any arm's (ten turns of a joint, 100 rad/s,
// 10⁴ rad/s², 100 m), so that only nonsense is refused and no answer is made of it.
std::vector<double> checked(const std::vector<double>& v, std::size_t n, const char* option, const char* what,
                            double limit) {
  if (v.size() != n)
    throw std::invalid_argument(
        fmt::format("{}: expected {} comma-separated numbers ({}), got {}", option, n, what, v.size()));
  for (const double x : v)
    if (!std::isfinite(x) || std::abs(x) > limit)
      throw std::invalid_argument(fmt::format("{}: {} is not a number in [{:g}, {:g}]", option, x, -limit, limit));
  return v;
}

Joints joints_of(const std::vector<double>& v, const char* option, const char* what, double limit, double scale = 1.0) {
  const auto c = checked(v, robot::kJoints, option, what, limit);
  Joints q;
  for (int i = 0; i < robot::kJoints; ++i) q[i] = c[static_cast<std::size_t>(i)] * scale;
  return q;
}

Joints joint_angles(const RobotOptions& o) {
  if (!o.q_deg.empty()) return joints_of(o.q_deg, "--q-deg", "joint angles in degrees", 3600, units::deg);
  return joints_of(o.q_rad, "--q-rad", "joint angles in radians", 20 * std::numbers::pi);
}

robot::RobotModel load(const RobotOptions& o) { return robot::load_robot(robot::resolve_robot(o.model)); }

void print(const json& j) { fmt::print("{}\n", j.dump(2)); }

void run_fk(const RobotOptions& o) { print(robot::pose_json(robot::Kinematics(load(o)).forward(joint_angles(o)))); }

void run_ik(const RobotOptions& o) {
  const robot::Kinematics kin(load(o));
  const auto filter = robot::ConfigurationFilter::parse(o.config);
  const auto xyz = checked(o.position, 3, "--position-mm", "x,y,z in mm", 1e5);
  const auto rpy = checked(o.rpy_deg, 3, "--rpy-deg", "roll,pitch,yaw in degrees about the fixed x, y, z axes", 3600);
  const robot::Pose target =
      robot::Pose::from_xyz_rpy(Vec3(xyz[0], xyz[1], xyz[2]) * units::mm, Vec3(rpy[0], rpy[1], rpy[2]) * units::deg);
  const json out = robot::ik_json(kin.inverse(target), filter);
  print(out);
  if (out["solutions"].empty()) exit_with(ExitStatus::refused);  // no solution: said by the exit status too
}

void run_jacobian(const RobotOptions& o) {
  Eigen::MatrixXd j = robot::Kinematics(load(o)).jacobian(joint_angles(o));
  j.topRows(3) /= units::mm;  // the tool's velocity in mm/s per rad/s
  print({{"jacobian", robot::matrix_json(j)}});
}

// Friction only enters torques, so the inertia matrix does not ask the file for it.
robot::DynamicsOptions dynamics_options(const RobotOptions& o, bool with_friction) {
  if (!(std::abs(o.gravity) <= 100)) throw std::invalid_argument("--gravity-m-s2: expected a number in [-100, 100]");
  if (!(o.payload >= 0 && o.payload <= 1000)) throw std::invalid_argument("--payload-kg: expected a mass in [0, 1000]");
  robot::DynamicsOptions d;
  d.gravity = o.gravity;
  d.payload.mass = o.payload;  // a point mass at the tool frame's origin
  d.motor_inertia = !o.no_motor;
  d.friction = with_friction && !o.no_friction;
  return d;
}

void run_rne(const RobotOptions& o) {
  const robot::Dynamics dyn(load(o), dynamics_options(o, true));
  const Joints tau = dyn.inverse(joint_angles(o), joints_of(o.qd, "--qd-rad-s", "joint velocities in rad/s", 100),
                                 joints_of(o.qdd, "--qdd-rad-s2", "joint accelerations in rad/s^2", 1e4));
  print({{"torque_nm", robot::vector_json(tau)}});
}

void run_inertia(const RobotOptions& o) {
  print(
      {{"inertia", robot::matrix_json(robot::Dynamics(load(o), dynamics_options(o, false)).inertia(joint_angles(o)))}});
}

void add_model(CLI::App* sub, RobotOptions& o) {
  sub->add_option("--model", o.model, "robot file, or the name of one in robots/ (e.g. puma560, puma560-thesis)")
      ->required();
}

void add_joints(CLI::App* sub, RobotOptions& o) {
  auto* angles = sub->add_option_group("joint angles", "give one of them");
  angles->add_option("--q-deg", o.q_deg, "joint angles a,b,c,d,e,f in degrees")->delimiter(',');
  angles->add_option("--q-rad", o.q_rad, "joint angles a,b,c,d,e,f in radians")->delimiter(',');
  angles->require_option(1);
}

void add_dynamics(CLI::App* sub, RobotOptions& o) {
  sub->add_option("--gravity-m-s2", o.gravity, "gravity along -z of the base")->default_val(9.81);
  sub->add_option("--payload-kg", o.payload, "point mass at the tool frame's origin")->default_val(0.0);
  sub->add_flag("--no-motor", o.no_motor, "leave out the motor inertia G^2 Jm");
  sub->add_flag("--no-friction", o.no_friction, "leave out the viscous and Coulomb friction");
}

}  // namespace

void register_robot_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("robot", "The arm model: kinematics and dynamics of a robot file (JSON on stdout)");
  cmd->require_subcommand(1);
  auto o = std::make_shared<RobotOptions>();

  auto* fk = cmd->add_subcommand("fk", "Forward kinematics: the tool pose in the base frame (position in mm)");
  add_model(fk, *o);
  add_joints(fk, *o);
  fk->callback([o] { run_fk(*o); });

  auto* ik = cmd->add_subcommand(
      "ik", "Inverse kinematics: every configuration reaching a tool pose; exit status 5 when there is none");
  add_model(ik, *o);
  ik->add_option("--position-mm", o->position, "tool position x,y,z in the base frame")->required()->delimiter(',');
  ik->add_option("--rpy-deg", o->rpy_deg, "tool orientation: roll,pitch,yaw about the base's x, y, z")
      ->required()
      ->delimiter(',');
  ik->add_option("--config", o->config, "only these: l/r (arm), u/d (elbow), n/f (wrist), e.g. lun");
  ik->callback([o] { run_ik(*o); });

  auto* jac = cmd->add_subcommand(
      "jacobian", "Geometric Jacobian at the tool: rows v (mm/s per rad/s) then omega (rad/s per rad/s), base frame");
  add_model(jac, *o);
  add_joints(jac, *o);
  jac->callback([o] { run_jacobian(*o); });

  auto* rne = cmd->add_subcommand("rne", "Inverse dynamics (recursive Newton-Euler): joint torques");
  add_model(rne, *o);
  add_joints(rne, *o);
  rne->add_option("--qd-rad-s", o->qd, "joint velocities")->required()->delimiter(',');
  rne->add_option("--qdd-rad-s2", o->qdd, "joint accelerations")->required()->delimiter(',');
  add_dynamics(rne, *o);
  rne->callback([o] { run_rne(*o); });

  auto* inertia = cmd->add_subcommand("inertia", "Joint-space inertia matrix");
  add_model(inertia, *o);
  add_joints(inertia, *o);
  inertia->add_option("--payload-kg", o->payload, "point mass at the tool frame's origin")->default_val(0.0);
  inertia->add_flag("--no-motor", o->no_motor, "leave out the motor inertia G^2 Jm");
  inertia->callback([o] { run_inertia(*o); });
}

}  // namespace workcell::cli
