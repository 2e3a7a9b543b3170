#include "workcell/control/command_streamer.hpp"

#include <cmath>
#include <limits>

namespace workcell::control {

CommandStreamer::CommandStreamer(plant::RobotPort& port, const Vec3& start)
    : port_(port), start_(start), desired_(start) {}

Vec3 CommandStreamer::commanded() const {
  return start_ + Vec3(static_cast<double>(sent_[0]), static_cast<double>(sent_[1]), static_cast<double>(sent_[2])) *
                      port_.quantum();
}

double CommandStreamer::commanded_rotation() const {
  return static_cast<double>(sent_rotation_) * port_.rotation_quantum();
}

CommandStreamer::Result CommandStreamer::send(const Vec3& increment, double rotation) {
  Result out;
  if (!all_finite(increment) || !std::isfinite(rotation)) {
    out.problem = Reason{Reason::Code::command_not_finite};
    port_.alter({});
    return out;
  }
  desired_ += increment;
  desired_rotation_ += rotation;
  const double q = port_.quantum();
  Vec3 delta;
  for (int i = 0; i < 3; ++i) delta[i] = static_cast<double>(std::llround((desired_[i] - start_[i]) / q) - sent_[i]);
  const double limit_counts = std::floor(port_.max_increment() / q);
  if (delta.norm() > limit_counts) {
    // Keep the direction; truncate toward zero so the clipped step stays within the limit.
    delta = (delta * (limit_counts / delta.norm())).unaryExpr([](double c) { return std::trunc(c); });
    out.clipped = true;
  }
  const double qr = port_.rotation_quantum();
  double turn = static_cast<double>(std::llround(desired_rotation_ / qr) - sent_rotation_);
  const double turn_limit = std::floor(port_.max_rotation_increment() / qr);
  if (std::abs(turn) > turn_limit) {
    turn = std::copysign(turn_limit, turn);
    out.clipped = true;
  }
  if (out.clipped) ++clipped_samples_;
  constexpr double max_count = std::numeric_limits<std::int32_t>::max();
  if (delta.cwiseAbs().maxCoeff() > max_count || std::abs(turn) > max_count) {
    out.problem = Reason{Reason::Code::command_overflow};
    port_.alter({});
    return out;
  }
  const plant::AlterCounts counts{
      {static_cast<std::int32_t>(delta[0]), static_cast<std::int32_t>(delta[1]), static_cast<std::int32_t>(delta[2])},
      static_cast<std::int32_t>(turn)};
  const auto reply = port_.alter(counts);
  if (!reply.accepted()) {
    out.problem = Reason{Reason::Code::robot_refused_increment};
    out.problem->alter = reply;
    return out;
  }
  for (std::size_t i = 0; i < 3; ++i) sent_[i] += counts.position[i];
  sent_rotation_ += counts.rotation;
  out.sent = true;
  return out;
}

}  // namespace workcell::control
