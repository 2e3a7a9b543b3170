// Forward kinematics, Jacobian, manipulability and singularities: against KDL, against values
// derived by hand, against Corke's documented figures, and the thesis's appendix H matrices.
#include <gtest/gtest.h>

#include <cmath>

#include "kdl_oracle.hpp"
#include "support.hpp"
#include "workcell/robot/kinematics.hpp"

namespace workcell::robot {
namespace {

using support::degrees;

constexpr int kSamples = 10000;

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

class KinematicsVsKdl : public ::testing::TestWithParam<RobotModel (*)()> {};

TEST_P(KinematicsVsKdl, ForwardKinematicsAndJacobianAgreeOverRandomConfigurations) {
  const RobotModel model = GetParam()();
  const Kinematics kin(model);
  const support::KdlArm kdl(model);
  std::mt19937 rng(7);
  double worst_position = 0, worst_rotation = 0, worst_jacobian = 0;
  for (int n = 0; n < kSamples; ++n) {
    const Joints q = support::random_joints(rng, model);
    const Pose ours = kin.forward(q), theirs = kdl.forward(q);
    worst_position = std::max(worst_position, (ours.position - theirs.position).norm());
    worst_rotation = std::max(worst_rotation, max_abs(ours.rotation - theirs.rotation));
    worst_jacobian = std::max(worst_jacobian, max_abs(kin.jacobian(q) - kdl.jacobian(q)));
  }
  EXPECT_LT(worst_position, 1e-9);
  EXPECT_LT(worst_rotation, 1e-12);
  EXPECT_LT(worst_jacobian, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Models, KinematicsVsKdl,
                         ::testing::Values(&support::puma560, &support::puma560_thesis, &support::modified_puma));

// Corke's PUMA in its arm plane: upper arm a2 from joint 2, forearm offset a3 then d4 to the wrist
// centre, the shoulder offset d3 along -y at q1 = 0. Written out here, independently of the DH code.
Vec3 corke_wrist_centre(double q2, double q3) {
  const double a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318;
  const double reach = a2 * std::cos(q2) + a3 * std::cos(q2 + q3) - d4 * std::sin(q2 + q3);
  const double height = a2 * std::sin(q2) + a3 * std::sin(q2 + q3) + d4 * std::cos(q2 + q3);
  return {reach, -d3, height};
}

TEST(CorkePuma560, NamedPosesMatchTheArmGeometryAndTheToolboxValues) {
  const RobotModel model = support::puma560();
  const Kinematics kin(model);
  for (const char* name : {"qz", "qr", "qs", "qn"}) {
    const Joints q = *model.pose(name);
    EXPECT_LT((kin.forward(q).position - corke_wrist_centre(q[1], q[2])).norm(), 1e-12) << name;
  }
  // fkine values printed by the toolbox (4 decimals).
  const Pose qz = kin.forward(*model.pose("qz"));
  EXPECT_LT((qz.position - Vec3(0.4521, -0.1500, 0.4318)).norm(), 1e-4);
  EXPECT_LT(max_abs(qz.rotation - Mat3::Identity()), 1e-12);
  const Pose qr = kin.forward(*model.pose("qr"));
  EXPECT_LT((qr.position - Vec3(0.0203, -0.1500, 0.8636)).norm(), 1e-4);
  EXPECT_LT(max_abs(qr.rotation - Mat3::Identity()), 1e-12);
  const Pose qn = kin.forward(*model.pose("qn"));
  EXPECT_LT((qn.position - Vec3(0.5963, -0.1501, -0.0144)).norm(), 1e-4);
  const Mat3 tool_horizontal = (Mat3() << 0, 0, 1, 0, 1, 0, -1, 0, 0).finished();
  EXPECT_LT(max_abs(qn.rotation - tool_horizontal), 1e-12);
}

TEST(CorkePuma560, JacobianAtQnMatchesTheToolbox) {
  const RobotModel model = support::puma560();
  // jacob0(qn) as the toolbox prints it; the last column is the tool's approach (1, 0, 0).
  Mat6 expected;
  expected << 0.1501, 0.0144, 0.3197, 0, 0, 0,  //
      0.5963, 0, 0, 0, 0, 0,                    //
      0, 0.5963, 0.2910, 0, 0, 0,               //
      0, 0, 0, 0.7071, 0, 1,                    //
      0, -1, -1, 0, -1, 0,                      //
      1, 0, 0, -0.7071, 0, 0;
  EXPECT_LT(max_abs(Kinematics(model).jacobian(*model.pose("qn")) - expected), 1e-4);
}

TEST(CorkePuma560, ManipulabilityIsTheClosedFormDeterminant) {
  // At the wrist centre J is block triangular; its arm block is the shoulder term (joint 1 moves the
  // wrist centre by its distance from the plane of axes 1, 2) times the planar two-link determinant
  // a2 (d4 c3 + a3 s3), and the wrist block is s5:
  // |det J| = a2 |d4 c3 + a3 s3| |a2 c2 + a3 c23 - d4 s23| |s5|.
  const RobotModel model = support::puma560();
  const Kinematics kin(model);
  const double a2 = 0.4318, a3 = 0.0203, d4 = 0.4318;
  std::mt19937 rng(3);
  for (int n = 0; n < 1000; ++n) {
    const Joints q = support::random_joints(rng, model);
    const double expected = a2 * std::abs(d4 * std::cos(q[2]) + a3 * std::sin(q[2])) *
                            std::abs(a2 * std::cos(q[1]) + a3 * std::cos(q[1] + q[2]) - d4 * std::sin(q[1] + q[2])) *
                            std::abs(std::sin(q[4]));
    EXPECT_NEAR(kin.manipulability(q), expected, 1e-12);
  }
  EXPECT_NEAR(kin.manipulability(*model.pose("qn")), 0.0786, 1e-4);  // toolbox maniplty(qn)
}

TEST(Singularities, EachIsDetectedNearItsPostureAndOnlyThere) {
  const RobotModel model = support::puma560();
  const Kinematics kin(model);
  const Joints qn = *model.pose("qn");
  const Singularity clear = kin.singularity(qn);
  EXPECT_FALSE(clear.any()) << clear.describe();
  EXPECT_TRUE(clear.describe().empty());

  Joints wrist = qn;
  wrist[4] = 1e-3;
  const Singularity w = kin.singularity(wrist);
  EXPECT_TRUE(w.near_wrist);
  EXPECT_FALSE(w.near_elbow || w.near_shoulder);
  EXPECT_NEAR(w.wrist, std::sin(1e-3), 1e-12);
  EXPECT_NE(w.describe().find("wrist"), std::string::npos);

  // Stretched: the forearm (a3, d4) in line with the upper arm, d4 c3 + a3 s3 = 0.
  const double a2 = 0.4318, a3 = 0.0203, d4 = 0.4318;
  Joints elbow = qn;
  elbow[2] = std::atan2(a3, d4) - M_PI / 2;
  const Singularity e = kin.singularity(elbow);
  EXPECT_TRUE(e.near_elbow);
  EXPECT_LT(e.elbow, 1e-12);
  EXPECT_FALSE(e.near_wrist || e.near_shoulder);

  // At qr the wrist centre is a3 = 20.3 mm off the plane of axes 1 and 2. With the elbow bent at
  // q3, the reach a2 c2 + a3 c23 - d4 s23 = A c2 + B s2 vanishes at q2 = atan2(A, -B).
  EXPECT_NEAR(kin.singularity(*model.pose("qr")).shoulder_m, a3, 1e-12);
  Joints shoulder = qn;
  shoulder[2] = -150.0 * M_PI / 180;
  const double A = a2 + a3 * std::cos(shoulder[2]) - d4 * std::sin(shoulder[2]);
  const double B = -a3 * std::sin(shoulder[2]) - d4 * std::cos(shoulder[2]);
  shoulder[1] = std::atan2(A, -B);
  const Singularity s = kin.singularity(shoulder);
  EXPECT_TRUE(s.near_shoulder);
  EXPECT_LT(s.shoulder_m, 1e-12);
  EXPECT_FALSE(s.near_wrist || s.near_elbow);
  EXPECT_LT(kin.manipulability(shoulder), 1e-12);
}

// Appendix H as printed: A1..A6 with the compensated theta5c, theta6c, in the thesis's frame 0.
Eigen::Matrix4d appendix_h(const Joints& t) {
  const double a1 = 0.4318, a2 = 0.02032, d1 = 0.14909, d2 = 0.43307, d3 = 0.05625;
  auto m = [](std::initializer_list<double> v) {
    Eigen::Matrix4d r;
    auto it = v.begin();
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) r(i, j) = i == 3 ? (j == 3 ? 1.0 : 0.0) : *it++;
    return r;
  };
  using std::cos, std::sin;
  const auto A1 = m({cos(t[0]), 0, -sin(t[0]), 0, sin(t[0]), 0, cos(t[0]), 0, 0, -1, 0, 0});
  const auto A2 = m({cos(t[1]), sin(t[1]), 0, a1 * cos(t[1]), sin(t[1]), -cos(t[1]), 0, a1 * sin(t[1]), 0, 0, -1, d1});
  const auto A3 = m({cos(t[2]), 0, sin(t[2]), a2 * cos(t[2]), sin(t[2]), 0, -cos(t[2]), a2 * sin(t[2]), 0, 1, 0, 0});
  const auto A4 = m({cos(t[3]), 0, -sin(t[3]), 0, sin(t[3]), 0, cos(t[3]), 0, 0, -1, 0, d2});
  const auto A5 = m({cos(t[4]), 0, sin(t[4]), 0, sin(t[4]), 0, -cos(t[4]), 0, 0, 1, 0, 0});
  const auto A6 = m({cos(t[5]), -sin(t[5]), 0, 0, sin(t[5]), cos(t[5]), 0, 0, 0, 0, 1, d3});
  return A1 * A2 * A3 * A4 * A5 * A6;
}

TEST(ThesisModel, ReproducesAppendixHWithTheCouplingCompensation) {
  const RobotModel model = support::puma560_thesis();
  ASSERT_TRUE(model.coupling);
  const Kinematics kin(model);
  // The thesis's frame 0 is puma560's base turned 180 degrees about x.
  Eigen::Matrix4d flip = Eigen::Matrix4d::Identity();
  flip(1, 1) = flip(2, 2) = -1;
  std::mt19937 rng(11);
  for (int n = 0; n < 1000; ++n) {
    const Joints encoder = support::random_vector(rng, 2.5);  // counter readings, thesis angles
    const Joints start = support::random_vector(rng, 2.5);
    // Appendix H's compensation, as printed.
    Joints theta = encoder;
    const double d4 = encoder[3] - start[3], d5 = encoder[4] - start[4];
    theta[4] = encoder[4] - d4 * 0.0139037;
    theta[5] = encoder[5] - (d4 * -0.0130401 + d5 * 0.1205560);
    const Joints compensated = model.coupling->compensate(encoder, start);
    EXPECT_LT((compensated - theta).cwiseAbs().maxCoeff(), 1e-15);
    const Pose p = kin.forward(model.joint_coordinates(compensated));
    Eigen::Matrix4d ours = Eigen::Matrix4d::Identity();
    ours.topLeftCorner<3, 3>() = p.rotation;
    ours.topRightCorner<3, 1>() = p.position;
    EXPECT_LT(max_abs(flip * ours - appendix_h(theta)), 1e-12);
  }
}

TEST(ThesisModel, IsPuma560WithinAboutAMillimetreForTheSameJoints) {
  RobotModel corke = support::puma560();
  corke.tool = Pose{Mat3::Identity(), Vec3(0, 0, 0.05625)};  // the thesis's flange
  const Kinematics a(corke), b(support::puma560_thesis());
  std::mt19937 rng(5);
  double largest = 0;
  for (int n = 0; n < 1000; ++n) {
    const Joints q = support::random_joints(rng, corke);
    const Pose pa = a.forward(q), pb = b.forward(q);
    EXPECT_LT(max_abs(pa.rotation - pb.rotation), 1e-12);
    largest = std::max(largest, (pa.position - pb.position).norm());
  }
  EXPECT_GT(largest, 0.5e-3);
  EXPECT_LT(largest, 3e-3);
}

TEST(Kinematics, RejectsAnArmThatIsNotPumaType) {
  RobotModel m = support::puma560();
  m.joints[4].a = 0.05;  // the wrist axes no longer meet
  EXPECT_THROW(Kinematics{m}, std::invalid_argument);
}

}  // namespace
}  // namespace workcell::robot
