#include "workcell/robot/chain.hpp"

#include "trig.hpp"
#include "walk.hpp"

namespace workcell::robot {

namespace {

// Tz(d) Tx(a) Rx(alpha)
Pose dh_step(double d, double a, double alpha) {
  Pose p;
  p.rotation << 1, 0, 0, 0, std::cos(alpha), -std::sin(alpha), 0, std::sin(alpha), std::cos(alpha);
  p.position = {a, 0.0, d};
  return p;
}

ChainStep step_of(double d, double a, double alpha) { return {d, a, std::cos(alpha), std::sin(alpha)}; }

}  // namespace

Chain::Chain(const RobotModel& model) {
  const auto& j = model.joints;
  for (int i = 0; i < kJoints; ++i) {
    sign_[i] = j[static_cast<std::size_t>(i)].sign;
    offset_[i] = j[static_cast<std::size_t>(i)].offset;
  }
  if (model.convention == DhConvention::standard) {
    // A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i): the step after joint i is row i's.
    root_ = model.base;
    for (std::size_t i = 0; i + 1 < kJoints; ++i) steps_[i] = step_of(j[i].d, j[i].a, j[i].alpha);
    tip_ = dh_step(j[5].d, j[5].a, j[5].alpha) * model.tool;
    for (std::size_t i = 0; i < kJoints; ++i) link_frames_[i] = dh_step(j[i].d, j[i].a, j[i].alpha);
  } else {
    // Craig: A_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i), row i holding alpha_{i-1}, a_{i-1}.
    root_ = model.base * dh_step(0.0, j[0].a, j[0].alpha);
    for (std::size_t i = 0; i + 1 < kJoints; ++i) steps_[i] = step_of(j[i].d, j[i + 1].a, j[i + 1].alpha);
    tip_ = dh_step(j[5].d, 0.0, 0.0) * model.tool;
    for (std::size_t i = 0; i < kJoints; ++i) link_frames_[i] = dh_step(j[i].d, 0.0, 0.0);
  }
}

void Chain::trig(const Joints& q, Joints& cos_theta, Joints& sin_theta) const {
  const Joints theta = sign_.cwiseProduct(q) + offset_;
  detail::sincos6(theta, sin_theta, cos_theta);
}

Pose Chain::tool_pose(const Joints& q) const {
  Joints c, s;
  trig(q, c, s);
  return detail::walk(*this, c, s, [](int, const Mat3&, const Vec3&) {});
}

void Chain::frames(const Joints& q, std::array<Pose, kJoints>& joint_frames, Pose& tool) const {
  Joints c, s;
  trig(q, c, s);
  tool = detail::walk(*this, c, s, [&](int i, const Mat3& r, const Vec3& p) {
    joint_frames[static_cast<std::size_t>(i)] = {r, p};
  });
}

}  // namespace workcell::robot
