#pragma once
// Ports for testing the controller's tasks without a plant: a robot port that records what it was
// sent, a belt whose counts a test sets, a counter board and a camera station a test scripts.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "workcell/geometry/vector.hpp"
#include "workcell/plant/ports.hpp"
#include "workcell/robot/counters.hpp"
#include "workcell/robot/model.hpp"

namespace test_support {

class RecordingPort final : public workcell::plant::RobotPort {
 public:
  double quantum() const override { return 1e-5; }
  double sample_period() const override { return 0.0288; }
  double max_increment() const override { return 0.01; }
  double rotation_quantum() const override { return 1e-5; }        // rad
  double max_rotation_increment() const override { return 0.05; }  // rad
  workcell::plant::AlterReply alter(const workcell::plant::AlterCounts& c) override {
    sent.push_back(c);
    return {};
  }
  bool faulted() const override { return fault; }
  workcell::Vec3 total() const {
    workcell::Vec3 t = workcell::Vec3::Zero();
    for (const auto& c : sent) t += workcell::Vec3(c.position[0], c.position[1], c.position[2]) * quantum();
    return t;
  }
  double total_rotation() const {
    double r = 0.0;
    for (const auto& c : sent) r += c.rotation * rotation_quantum();
    return r;
  }
  std::vector<workcell::plant::AlterCounts> sent;
  bool fault = false;
};

class SetBelt final : public workcell::plant::BeltSensor {
 public:
  std::int64_t counts() const override { return count; }
  double resolution() const override { return 1e-4; }
  std::int64_t count = 0;
};

// The counter registers with the arm at joint coordinates `q`, the counters having been preset at
// the DH angles `preset`: what the plant's arm does (the wrist coupling of appendix H turns the
// joint-5 and joint-6 encoders too).
inline workcell::robot::CounterRegisters registers_at(const workcell::robot::RobotModel& model,
                                                      const workcell::robot::Joints& q,
                                                      const workcell::robot::Joints& preset) {
  workcell::robot::JointCounters counters(model.encoders.value());
  counters.preset(preset);
  const workcell::robot::Joints theta = model.dh_angles(q);
  counters.follow(model.coupling ? model.coupling->couple(theta, preset) : theta);
  return counters.registers();
}

class SetBoard final : public workcell::plant::JointEncoderBoard {
 public:
  std::array<std::uint16_t, 6> registers() const override { return counts; }
  std::array<double, 6> preset_angles() const override { return preset; }
  // Preset at the posture q0 (joint coordinates) and reading it.
  void preset_at(const workcell::robot::RobotModel& model, const workcell::robot::Joints& q0) {
    const workcell::robot::Joints theta0 = model.dh_angles(q0);
    for (int j = 0; j < 6; ++j) preset[static_cast<std::size_t>(j)] = theta0[j];
    counts = registers_at(model, q0, theta0);
  }
  // The arm moved to q since the preset.
  void move_to(const workcell::robot::RobotModel& model, const workcell::robot::Joints& q) {
    counts = registers_at(model, q, workcell::robot::Joints(preset.data()));
  }
  std::array<std::uint16_t, 6> counts{};
  std::array<double, 6> preset{};
};

// A camera whose detector fires when a test says, and whose analysis gives a test's observation.
class ScriptedCamera final : public workcell::plant::CameraPort {
 public:
  std::optional<DetectorEvent> detection() const override { return event; }
  double belt_position() const override { return belt; }
  workcell::plant::FrameAnalysis take_first_frame() override {
    ++first_frames;
    return analysis;
  }
  std::string refusal_detail() const override { return "scripted"; }
  std::optional<DetectorEvent> event;
  double belt = 0.0;
  workcell::plant::FrameAnalysis analysis;
  int first_frames = 0;
};

}  // namespace test_support
