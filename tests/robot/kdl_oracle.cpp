#include "kdl_oracle.hpp"

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

namespace workcell::robot::support {

namespace {

KDL::JntArray to_kdl(const Joints& q) {
  KDL::JntArray a(kJoints);
  for (int i = 0; i < kJoints; ++i) a(static_cast<unsigned>(i)) = q[i];
  return a;
}

KDL::RigidBodyInertia to_kdl(double mass, const Vec3& com, const Mat3& i) {
  return KDL::RigidBodyInertia(mass, KDL::Vector(com.x(), com.y(), com.z()),
                               KDL::RotationalInertia(i(0, 0), i(1, 1), i(2, 2), i(0, 1), i(0, 2), i(1, 2)));
}

}  // namespace

KDL::Frame to_kdl(const Pose& p) {
  const Mat3& r = p.rotation;
  return KDL::Frame(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)),
                    KDL::Vector(p.position.x(), p.position.y(), p.position.z()));
}

Pose from_kdl(const KDL::Frame& f) {
  Pose p;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.rotation(r, c) = f.M(static_cast<unsigned>(r), static_cast<unsigned>(c));
    p.position[r] = f.p(static_cast<unsigned>(r));
  }
  return p;
}

KdlArm::KdlArm(const RobotModel& model, const Payload& payload) {
  chain_.addSegment(KDL::Segment("base", KDL::Joint(KDL::Joint::None), to_kdl(model.base)));
  for (std::size_t i = 0; i < kJoints; ++i) {
    const JointSpec& j = model.joints[i];
    // KDL's Segment drops a joint's offset (1.5), so it goes into a fixed turn before the joint.
    const KDL::Joint joint(j.name, KDL::Joint::RotZ, j.sign);
    const KDL::Segment offset("offset", KDL::Joint(KDL::Joint::None), KDL::Frame(KDL::Rotation::RotZ(j.offset)));
    KDL::RigidBodyInertia inertia = KDL::RigidBodyInertia::Zero();
    if (model.links) inertia = to_kdl((*model.links)[i].mass, (*model.links)[i].com, (*model.links)[i].inertia);
    if (model.convention == DhConvention::standard) {
      chain_.addSegment(offset);
      chain_.addSegment(KDL::Segment(j.name, joint, KDL::Frame::DH(j.a, j.alpha, j.d, 0.0), inertia));
    } else {
      chain_.addSegment(
          KDL::Segment("twist", KDL::Joint(KDL::Joint::None), KDL::Frame::DH_Craig1989(j.a, j.alpha, 0.0, 0.0)));
      chain_.addSegment(offset);
      chain_.addSegment(KDL::Segment(j.name, joint, KDL::Frame(KDL::Vector(0.0, 0.0, j.d)), inertia));
    }
  }
  chain_.addSegment(KDL::Segment("tool", KDL::Joint(KDL::Joint::None), to_kdl(model.tool),
                                 to_kdl(payload.mass, payload.com, payload.inertia)));
}

Pose KdlArm::forward(const Joints& q) const {
  KDL::ChainFkSolverPos_recursive fk(chain_);
  KDL::Frame f;
  fk.JntToCart(to_kdl(q), f);
  return from_kdl(f);
}

Mat6 KdlArm::jacobian(const Joints& q) const {
  KDL::ChainJntToJacSolver solver(chain_);
  KDL::Jacobian j(kJoints);
  solver.JntToJac(to_kdl(q), j);
  return j.data;
}

Joints KdlArm::inverse(const Joints& q, const Joints& qd, const Joints& qdd, double gravity) const {
  KDL::ChainIdSolver_RNE solver(chain_, KDL::Vector(0.0, 0.0, -gravity));
  KDL::JntArray tau(kJoints);
  const KDL::Wrenches external(chain_.getNrOfSegments(), KDL::Wrench::Zero());
  solver.CartToJnt(to_kdl(q), to_kdl(qd), to_kdl(qdd), external, tau);
  return tau.data;
}

Mat6 KdlArm::inertia(const Joints& q) const {
  KDL::ChainDynParam solver(chain_, KDL::Vector(0.0, 0.0, -9.81));
  KDL::JntSpaceInertiaMatrix m(kJoints);
  solver.JntToMass(to_kdl(q), m);
  return m.data;
}

}  // namespace workcell::robot::support
