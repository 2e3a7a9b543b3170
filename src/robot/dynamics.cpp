#include "workcell/robot/dynamics.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "walk.hpp"

namespace workcell::robot {

namespace {

// The rotation between consecutive joint frames is Rx(alpha) Rz(theta); applying it (or its
// transpose) to a vector takes eight multiplications instead of a 3x3 product.
Vec3 rz(double c, double s, const Vec3& v) { return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()}; }
Vec3 rz_t(double c, double s, const Vec3& v) { return {c * v.x() + s * v.y(), c * v.y() - s * v.x(), v.z()}; }
Vec3 rx(const ChainStep& st, const Vec3& v) {
  return {v.x(), st.cos_alpha * v.y() - st.sin_alpha * v.z(), st.sin_alpha * v.y() + st.cos_alpha * v.z()};
}
Vec3 rx_t(const ChainStep& st, const Vec3& v) {
  return {v.x(), st.cos_alpha * v.y() + st.sin_alpha * v.z(), st.cos_alpha * v.z() - st.sin_alpha * v.y()};
}

// Inertia about a point displaced by d from the centre of mass, less the inertia about the centre.
Mat3 parallel_axis(double mass, const Vec3& d) {
  return mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
}

}  // namespace

Dynamics::Dynamics(const RobotModel& model, const DynamicsOptions& options) : chain_(model), options_(options) {
  if (!model.links)
    throw std::invalid_argument(model.name + " (" + model.source +
                                "): the robot file has no link mass data ([joint.link])");
  if ((options.motor_inertia || options.friction) && !model.drives)
    throw std::invalid_argument(
        model.name + " (" + model.source +
        "): the robot file has no drive data ([joint.drive]) for the motor inertia and friction");
  for (std::size_t i = 0; i < kJoints; ++i) {
    const LinkInertia& l = (*model.links)[i];
    const Pose& frame = chain_.link_frame(static_cast<int>(i));
    body_[i] = {l.mass, frame * l.com, frame.rotation * l.inertia * frame.rotation.transpose()};
  }
  if (options.payload.mass > 0.0) {
    // The payload joins the last link: combined mass, centre and inertia about the new centre.
    Body& last = body_[kJoints - 1];
    const Payload& p = options.payload;
    const Vec3 com = chain_.tip() * p.com;
    const double mass = last.mass + p.mass;
    const Vec3 centre = (last.mass * last.com + p.mass * com) / mass;
    last.inertia += chain_.tip().rotation * p.inertia * chain_.tip().rotation.transpose() +
                    parallel_axis(last.mass, last.com - centre) + parallel_axis(p.mass, com - centre);
    last.mass = mass;
    last.com = centre;
  }
  if (model.drives) {
    for (int i = 0; i < kJoints; ++i) {
      const Drive& d = (*model.drives)[static_cast<std::size_t>(i)];
      const double g = std::abs(d.gear_ratio);
      rotor_inertia_[i] = g * g * d.motor_inertia;
      viscous_[i] = g * g * d.viscous;
      coulomb_positive_[i] = g * d.coulomb_positive;
      coulomb_negative_[i] = g * d.coulomb_negative;
    }
  }
}

Joints Dynamics::rigid_body(const Joints& q, const Joints& qd, const Joints& qdd, double g) const {
  Joints c, s;
  chain_.trig(q, c, s);
  const Joints& sign = chain_.sign();
  std::array<Vec3, kJoints> force, moment;
  // Outward: angular velocity and acceleration and the linear acceleration of each joint frame's
  // origin, in that frame; the base accelerating upwards at g stands for gravity.
  Vec3 w = Vec3::Zero(), wd = Vec3::Zero();
  Vec3 vd = chain_.root().rotation.transpose() * Vec3(0.0, 0.0, g);
  for (int i = 0; i < kJoints; ++i) {
    if (i > 0) {
      const ChainStep& st = chain_.step(i - 1);
      const Vec3 p(st.a, 0.0, st.d);
      vd += wd.cross(p) + w.cross(w.cross(p));
      w = rx_t(st, w);
      wd = rx_t(st, wd);
      vd = rx_t(st, vd);
    }
    w = rz_t(c[i], s[i], w);
    wd = rz_t(c[i], s[i], wd);
    vd = rz_t(c[i], s[i], vd);
    const double rate = sign[i] * qd[i];
    wd += Vec3(w.y() * rate, -w.x() * rate, sign[i] * qdd[i]);  // + w x z rate + z acceleration
    w.z() += rate;
    const Body& b = body_[static_cast<std::size_t>(i)];
    const Vec3 vc = vd + wd.cross(b.com) + w.cross(w.cross(b.com));
    force[static_cast<std::size_t>(i)] = b.mass * vc;
    moment[static_cast<std::size_t>(i)] = b.inertia * wd + w.cross(b.inertia * w);
  }
  // Inward: force and moment (about the frame's origin) that link i-1 exerts on link i.
  Joints tau;
  Vec3 f = Vec3::Zero(), n = Vec3::Zero();
  for (int i = kJoints - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    if (i + 1 < kJoints) {
      const ChainStep& st = chain_.step(i);
      f = rx(st, rz(c[i + 1], s[i + 1], f));
      n = rx(st, rz(c[i + 1], s[i + 1], n)) + Vec3(st.a, 0.0, st.d).cross(f);
    }
    n += body_[k].com.cross(force[k]) + moment[k];
    f += force[k];
    tau[i] = sign[i] * n.z();
  }
  return tau;
}

Joints Dynamics::friction(const Joints& qd) const {
  Joints tau = Joints::Zero();
  if (!options_.friction) return tau;
  for (int i = 0; i < kJoints; ++i) {
    const double coulomb = qd[i] > 0 ? coulomb_positive_[i] : qd[i] < 0 ? coulomb_negative_[i] : 0.0;
    const double scale = options_.coulomb_smoothing > 0 ? std::tanh(std::abs(qd[i]) / options_.coulomb_smoothing) : 1.0;
    tau[i] = viscous_[i] * qd[i] + coulomb * scale;
  }
  return tau;
}

Joints Dynamics::inverse(const Joints& q, const Joints& qd, const Joints& qdd) const {
  Joints tau = rigid_body(q, qd, qdd, options_.gravity);
  if (options_.motor_inertia) tau += rotor_inertia_.cwiseProduct(qdd);
  if (options_.friction) tau += friction(qd);
  return tau;
}

Joints Dynamics::gravity(const Joints& q) const {
  return rigid_body(q, Joints::Zero(), Joints::Zero(), options_.gravity);
}

Mat6 Dynamics::inertia(const Joints& q) const {
  // Composite rigid bodies in the base frame: for each joint j, the wrench (moment about the base
  // origin, force) that accelerates links j..6 at unit rate about axis j; M_ij is its power on
  // joint i's unit motion.
  Joints c, s;
  chain_.trig(q, c, s);
  std::array<Vec3, kJoints> axis, origin, line, centre;  // line: origin x axis
  std::array<Mat3, kJoints> rotation;
  detail::walk(chain_, c, s, [&](int i, const Mat3& r, const Vec3& p) {
    const auto k = static_cast<std::size_t>(i);
    axis[k] = chain_.sign()[i] * r.col(2);
    origin[k] = p;
    line[k] = p.cross(axis[k]);
    rotation[k] = r;
    centre[k] = r * body_[k].com + p;
  });
  Mat6 m;
  double mass = 0.0;
  Vec3 first_moment = Vec3::Zero();
  Mat3 about_origin = Mat3::Zero();
  for (int j = kJoints - 1; j >= 0; --j) {
    const auto k = static_cast<std::size_t>(j);
    const Body& b = body_[k];
    mass += b.mass;
    first_moment += b.mass * centre[k];
    about_origin += rotation[k] * b.inertia * rotation[k].transpose() + parallel_axis(b.mass, centre[k]);
    // line[k] is also the velocity of the base origin when turning about axis j at unit rate.
    const Vec3 force = axis[k].cross(first_moment - mass * origin[k]);
    const Vec3 torque = about_origin * axis[k] + first_moment.cross(line[k]);
    for (int i = 0; i <= j; ++i) {
      const auto l = static_cast<std::size_t>(i);
      m(i, j) = m(j, i) = axis[l].dot(torque) + line[l].dot(force);
    }
  }
  if (options_.motor_inertia) m.diagonal() += rotor_inertia_;
  return m;
}

Joints Dynamics::forward(const Joints& q, const Joints& qd, const Joints& tau) const {
  const Joints bias = inverse(q, qd, Joints::Zero());
  return inertia(q).llt().solve(tau - bias);
}

}  // namespace workcell::robot
