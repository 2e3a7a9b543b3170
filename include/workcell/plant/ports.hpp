#pragma once
// What the controller sees of the plant, simulated or real: the robot's ALTER-like port, the joint
// encoder board, the belt encoder and the camera station. The controller's tasks talk only to
// these; the simulator implements them over its models (sim/), a driver for a real cell over its
// hardware link. Everything here is plain data with codes: the periodic path never carries text.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "workcell/geometry/vector.hpp"
#include "workcell/vision/analysis.hpp"
#include "workcell/vision/wrist_camera.hpp"

namespace workcell::plant {

// One incremental command: integer counts of the port's position quantum per axis (x, y, z of the
// cell frame), and of its rotation quantum about the cell's vertical axis (the tool's roll about
// the base z, counter-clockwise seen from above). `AlterCounts{dx, dy, dz}` moves without turning.
struct AlterCounts {
  std::array<std::int32_t, 3> position{};
  std::int32_t rotation = 0;
  bool operator==(const AlterCounts&) const = default;
};

struct AlterReply {
  enum class Refusal : std::uint8_t { none, no_sample_open, over_speed_limit, over_rotation_limit };
  Refusal refusal = Refusal::none;  // refused: the robot then holds for this sample
  double increment = 0.0;           // m, |increment| (over_speed_limit); rad, |rotation| (over_rotation_limit)
  double limit = 0.0;               // m or rad per sample, the limit it exceeds
  bool accepted() const { return refusal == Refusal::none; }
};
std::string describe(const AlterReply& reply);

class RobotPort {
 public:
  virtual ~RobotPort() = default;
  virtual double quantum() const = 0;                 // metres per count
  virtual double sample_period() const = 0;           // s, one increment per period
  virtual double max_increment() const = 0;           // metres, largest accepted |increment| per period
  virtual double rotation_quantum() const = 0;        // rad per rotation count
  virtual double max_rotation_increment() const = 0;  // rad, largest accepted |rotation| per period
  // The increment for the current sample period; at most one per period (a later call replaces it).
  virtual AlterReply alter(const AlterCounts& counts) = 0;
  // Set when the robot stopped on its own (joint limit, singularity, servo fault); the robot's
  // driver says why at the edge.
  virtual bool faulted() const = 0;
};

// The joint-angle acquisition board of the thesis (2.4.2, appendix B): six 16-bit up/down counters
// on the joint encoders, preset at a known posture.
class JointEncoderBoard {
 public:
  virtual ~JointEncoderBoard() = default;
  virtual std::array<std::uint16_t, 6> registers() const = 0;
  // The DH joint angles (rad) the counters were preset at: the thesis's θ40, θ50 for the coupling.
  virtual std::array<double, 6> preset_angles() const = 0;
};

class BeltSensor {
 public:
  virtual ~BeltSensor() = default;
  virtual std::int64_t counts() const = 0;
  virtual double resolution() const = 0;  // metres per count
};

// A part's name as a fixed-size code (no heap on the periodic path); "" when none.
struct PartName {
  std::array<char, 32> chars{};
  static PartName of(std::string_view name);
  std::string_view view() const;
};

// What the camera station's frames of one part give, and how long their analysis takes.
struct FrameAnalysis {
  bool found = false;  // a part was identified and located
  // The effector's target on the part at the first frame: centroid x, y and Z_d (cell frame, m).
  Vec3 position = Vec3::Zero();
  std::int64_t belt_counts = 0;                                    // belt encoder reading at the first frame
  double theta = 0.0;                                              // rad, orientation on the belt
  double symmetry = 0.0;                                           // rad, orientation is reported modulo this (0: none)
  PartName identity;                                               // library name, "unknown", or "ground-truth"
  double confidence = 1.0;                                         // 0..1
  vision::RefusalReason refusal = vision::RefusalReason::no_part;  // when not found
  int frames = 1;                  // frames the part needs (each l_f of belt travel after the first)
  std::vector<double> processing;  // s, analysis time of each frame (filled once per part)
  double matching = 0.0;           // s, after the last frame
};

// The camera station over the belt with its detector barrier (2.1): the controller polls the
// detector, triggers the first frame, and follows the belt travel for the next ones.
class CameraPort {
 public:
  virtual ~CameraPort() = default;
  struct DetectorEvent {
    double time = 0.0;           // s
    double belt_position = 0.0;  // m of belt travel at the event, as the frame trigger counts it
  };
  // The detector's event, on the step it happens.
  virtual std::optional<DetectorEvent> detection() const = 0;
  // Belt travel as the frame trigger counts it, m.
  virtual double belt_position() const = 0;
  // Takes the first frame of a part now; the result holds what all its frames give. Called once
  // per part: its analysis is not on the periodic path.
  virtual FrameAnalysis take_first_frame() = 0;
  // The analysis's own words for its last refusal (for the summary and the log).
  virtual std::string refusal_detail() const = 0;
};

// The auxiliary camera on the wrist (appendix I.3, appendix K): a binary camera turning with the
// effector, lit by a strobe that must recharge between frames. What a frame gives is the boundary
// points of the silhouettes in it and where the effector stood (its joint counters), both in the
// cell's plane (mm; vision/wrist_camera.hpp).
struct WristFrame {
  bool taken = false;  // false: the strobe had not recharged
  vision::PlanePose effector;
  std::vector<vision::Vec2> boundary;
};

class WristCameraPort {
 public:
  virtual ~WristCameraPort() = default;
  // Takes a frame now, the camera turned as the wrist really is (its rotation in `effector`).
  // Called once per measurement: not on the periodic path.
  virtual WristFrame take_frame() = 0;
};

}  // namespace workcell::plant
