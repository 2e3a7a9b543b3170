// `workcell robot ...` as a user runs it: JSON out, clear errors and a non-zero exit for bad input.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli.hpp"
#include "support/paths.hpp"
#include "workcell/robot/dynamics.hpp"
#include "workcell/robot/kinematics.hpp"

namespace workcell::robot {
namespace {

using nlohmann::json;

class RobotCli : public test::CliTest {
 protected:
  static test::CliRun run_robot(const std::string& args) { return run("robot " + args); }
  // The JSON printed by a command expected to succeed.
  static json ok(const std::string& args) {
    const auto r = run_robot(args);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
    return json::parse(r.out);
  }
};

TEST_F(RobotCli, ForwardKinematicsAtQzIsTheLShape) {
  const json j = ok("fk --model puma560 --q-deg 0,0,0,0,0,0");
  // Upper arm a2 along x, forearm a3 further then d4 up, the shoulder offset d3 to the right.
  EXPECT_NEAR(j["position_mm"][0].get<double>(), 431.8 + 20.3, 1e-9);
  EXPECT_NEAR(j["position_mm"][1].get<double>(), -150.05, 1e-9);
  EXPECT_NEAR(j["position_mm"][2].get<double>(), 431.8, 1e-9);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(j["rotation"][r][c].get<double>(), r == c ? 1.0 : 0.0, 1e-12);
  const json rad = ok("fk --model " + workcell::test::source_dir() +
                      "/robots/puma560.toml --q-rad 0,0.7853981633974483,3.141592653589793,0,0.7853981633974483,0");
  const Vec3 qn = Kinematics(load_robot(resolve_robot("puma560")))
                      .forward(*load_robot(resolve_robot("puma560")).pose("qn"))
                      .position;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(rad["position_mm"][i].get<double>(), qn[i] * 1e3, 1e-9);
}

TEST_F(RobotCli, InverseKinematicsPrintsEveryConfigurationOrTheChosenOnes) {
  const std::string pose = "--position-mm 450,-150,-250 --rpy-deg 180,0,0";
  const json all = ok("ik --model puma560-thesis " + pose);
  ASSERT_EQ(all["solutions"].size(), 8U);
  const Kinematics kin(load_robot(resolve_robot("puma560-thesis")));
  for (const auto& s : all["solutions"]) {
    Joints q;
    for (int i = 0; i < kJoints; ++i) q[i] = s["q_deg"][static_cast<std::size_t>(i)].get<double>() * M_PI / 180;
    EXPECT_LT((kin.forward(q).position - Vec3(0.45, -0.15, -0.25)).norm(), 1e-9) << s.dump();
    EXPECT_LT((kin.forward(q).rotation.col(2) - Vec3(0, 0, -1)).norm(), 1e-9);
  }
  const json one = ok("ik --model puma560-thesis " + pose + " --config ruf");
  ASSERT_EQ(one["solutions"].size(), 1U);
  EXPECT_EQ(one["solutions"][0]["config"], "ruf");
  EXPECT_TRUE(one["solutions"][0]["within_limits"].get<bool>());
  // No solution is an answer, printed, with its exit status (docs/cli.md#exit-status).
  const auto unreachable = run_robot("ik --model puma560 --position-mm 2000,0,0 --rpy-deg 0,0,0");
  EXPECT_EQ(unreachable.status, 5) << unreachable.err;
  const json far = json::parse(unreachable.out);
  EXPECT_TRUE(far["solutions"].empty());
  EXPECT_NE(far["failure"].get<std::string>().find("out of reach"), std::string::npos);
}

TEST_F(RobotCli, JacobianRowsAreVelocityThenAngularVelocity) {
  const json j = ok("jacobian --model puma560 --q-deg 0,45,180,0,45,0");
  ASSERT_EQ(j["jacobian"].size(), 6U);
  // Joint 1 turns about +z: v = z x p with p = (596.3, -150.05, -14.4) mm.
  EXPECT_NEAR(j["jacobian"][0][0].get<double>(), 150.05, 1e-6);
  EXPECT_NEAR(j["jacobian"][1][0].get<double>(), 596.3, 0.1);
  EXPECT_NEAR(j["jacobian"][5][0].get<double>(), 1.0, 1e-12);
}

TEST_F(RobotCli, InverseDynamicsAndInertiaWithTheirOptions) {
  const RobotModel model = load_robot(resolve_robot("puma560"));
  const Joints qn = *model.pose("qn");
  const std::string at_qn = "--model puma560 --q-deg 0,45,180,0,45,0";
  const json g = ok("rne " + at_qn + " --qd-rad-s 0,0,0,0,0,0 --qdd-rad-s2 0,0,0,0,0,0");
  EXPECT_NEAR(g["torque_nm"][1].get<double>(), 31.6399, 1e-4);  // Corke's gravload(qn)
  // Every option reaches the model: compare with the library given the same options.
  DynamicsOptions o;
  o.gravity = 1.62;
  o.payload.mass = 2.0;
  o.motor_inertia = o.friction = false;
  const Joints qd = Joints::Constant(0.5), qdd = Joints::Constant(-2.0);
  const json t =
      ok("rne " + at_qn +
         " --qd-rad-s 0.5,0.5,0.5,0.5,0.5,0.5 --qdd-rad-s2 -2,-2,-2,-2,-2,-2 --gravity-m-s2 1.62 --payload-kg 2"
         " --no-motor --no-friction");
  const Joints expected = Dynamics(model, o).inverse(qn, qd, qdd);
  for (int i = 0; i < kJoints; ++i)
    EXPECT_NEAR(t["torque_nm"][static_cast<std::size_t>(i)].get<double>(), expected[i], 1e-9);
  // Joint 6 turns link 6 about its own axis: Izz6 + G^2 Jm, and Izz6 alone without the motor.
  const double g6 = 76.686;
  EXPECT_NEAR(ok("inertia " + at_qn)["inertia"][5][5].get<double>(), 0.04e-3 + g6 * g6 * 33e-6, 1e-12);
  const json bare = ok("inertia " + at_qn + " --no-motor --payload-kg 2");
  const Mat6 m = Dynamics(model, o).inertia(qn);
  for (int r = 0; r < kJoints; ++r)
    for (int c = 0; c < kJoints; ++c)
      EXPECT_NEAR(bare["inertia"][static_cast<std::size_t>(r)][static_cast<std::size_t>(c)].get<double>(), m(r, c),
                  1e-12);
}

TEST_F(RobotCli, BadInputIsRefusedWithAClearMessage) {
  auto r = run_robot("fk --model puma560 --q-deg 1,2,3");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--q-deg: expected 6"), std::string::npos) << r.err;
  r = run_robot("fk --model no-such-robot --q-deg 0,0,0,0,0,0");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("no-such-robot"), std::string::npos) << r.err;
  r = run_robot("ik --model puma560 --position-mm 500,0,0 --rpy-deg 0,0,0 --config lr");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("contradicts"), std::string::npos) << r.err;
  r = run_robot("rne --model puma560-thesis --q-deg 0,0,0,0,0,0 --qd-rad-s 0,0,0,0,0,0 --qdd-rad-s2 0,0,0,0,0,0");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("no link mass data"), std::string::npos) << r.err;

  // Issue 15: nonsense numbers gave an all-null pose or torque with exit status 0.
  r = run_robot("fk --model puma560 --q-deg 1e308,0,0,0,0,0");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--q-deg: 1e+308 is not a number in [-3600, 3600]"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  r = run_robot("rne --model puma560 --q-deg 0,0,0,0,0,0 --qd-rad-s 1e308,0,0,0,0,0 --qdd-rad-s2 0,0,0,0,0,0");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--qd-rad-s: 1e+308 is not a number in [-100, 100]"), std::string::npos) << r.err;
  r = run_robot("ik --model puma560 --position-mm 1e300,0,0 --rpy-deg 0,0,0");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--position-mm: 1e+300 is not a number in [-100000, 100000]"), std::string::npos) << r.err;

  const auto bad = dir_ / "bad-robot.toml";
  std::string text = test::slurp(workcell::test::source_dir() + "/robots/puma560.toml");
  text.replace(text.find("a_m = 0.4318"), 12, "a_m = \"long\"");
  std::ofstream(bad) << text;
  r = run_robot("fk --model " + bad.string() + " --q-deg 0,0,0,0,0,0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(bad.string() + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("joint[1].a_m"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace workcell::robot
