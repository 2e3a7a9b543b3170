#pragma once
// The messages of the robot link and the sensor link (docs/protocol.md): the ALTER port's successor,
// where every period the robot sends its state and the controller answers with that period's
// incremental Cartesian command, and the sensor side sends the belt, the detector and each part's
// analysis. Plain data of fixed size (no heap), so a message can be built, sent and received on the
// periodic path. wire.hpp turns them into packets and back.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

#include "workcell/plant/ports.hpp"
#include "workcell/vision/analysis.hpp"

namespace workcell::link {

inline constexpr std::uint16_t kProtocolVersion = 2;  // 2: the effector's rotation
inline constexpr int kJoints = 6;
inline constexpr int kMaxFrames = 64;  // frames of one part: control::Observation::kMaxFrames
inline constexpr int kFrameWidthPx = 128;
inline constexpr int kFrameRows = 64;
inline constexpr std::size_t kFrameBytes = kFrameWidthPx / 8 * kFrameRows;  // 1024
inline constexpr std::size_t kMaxRefusalDetailBytes = 255;                  // its length travels as one byte

enum class MessageType : std::uint16_t {
  hello = 1,
  bye = 2,
  robot_config = 16,
  robot_state = 17,
  robot_command = 18,
  sensor_state = 32,
  part_analysis = 33,
  camera_frame = 34,
  cell_truth = 48,
};
std::string_view to_string(MessageType type);  // "robot_state"…, "unknown" for another value

enum class Role : std::uint16_t { robot = 1, sensor = 2, controller = 3 };

// First packet of a sender: the receiver restarts its sequence filter for that peer.
struct Hello {
  static constexpr MessageType kType = MessageType::hello;
  Role role = Role::robot;
  bool operator==(const Hello&) const = default;
};

struct Bye {
  static constexpr MessageType kType = MessageType::bye;
  enum class Reason : std::uint16_t { shutdown = 0, fault = 1, timeout = 2 };
  Reason reason = Reason::shutdown;
  bool operator==(const Bye&) const = default;
};

// Robot → controller after its Hello, and whenever a command asks for it: what RobotPort and
// JointEncoderBoard tell the controller once.
struct RobotConfig {
  static constexpr MessageType kType = MessageType::robot_config;
  double quantum = 0.0;                         // m per count of a command
  double sample_period = 0.0;                   // s, one command per period (τs)
  double max_increment = 0.0;                   // m, largest |increment| the robot accepts per period
  double rotation_quantum = 0.0;                // rad per rotation count of a command
  double max_rotation_increment = 0.0;          // rad, largest |rotation| the robot accepts per period
  std::array<double, kJoints> preset_angles{};  // rad, DH angles the joint counters were preset at
  // N: periods without a valid command after which the robot stops with a command-timeout fault.
  std::uint16_t command_timeout_periods = 0;
  bool operator==(const RobotConfig&) const = default;
};

// Why the robot stopped. Codes from 0x8000 up are the robot's own.
enum class FaultCode : std::uint16_t {
  none = 0,
  command_timeout = 1,  // no valid command for N periods
  joint_limit = 2,
  singularity = 3,
  servo = 4,
  emergency_stop = 5,
  stop_requested = 6,  // the controller's command asked for a stop
};
inline constexpr std::uint16_t kFirstRobotFaultCode = 0x8000;
std::string describe(FaultCode code);  // "command timeout (…)"; a robot's own code in hex

// What happened to the command for the previous period.
enum class CommandResult : std::uint16_t {
  applied = 0,
  missed = 1,            // no valid command for that state arrived in time: held
  over_speed_limit = 2,  // |increment| above max_increment, or |rotation| above max_rotation_increment: refused, held
  hold_requested = 3,
  not_ready = 4,  // not ready or faulted: held
};

// Robot → controller, every period, as soon as the joint counters are latched.
struct RobotState {
  static constexpr MessageType kType = MessageType::robot_state;
  std::uint64_t cycle = 0;           // period index since the robot's Hello
  std::uint64_t sample_time_ns = 0;  // robot's CLOCK_MONOTONIC when the counters were latched
  bool ready = false;                // servo on, commands are applied
  bool holding = true;               // the previous period applied no command (command_result says why)
  bool fault = false;                // stopped; fault_code says why
  bool command_timeout = false;      // the fault is the command timeout
  FaultCode fault_code = FaultCode::none;
  CommandResult command_result = CommandResult::not_ready;
  std::array<std::uint16_t, kJoints> joint_registers{};  // the 16-bit joint counters (JointEncoderBoard)
  std::uint32_t applied_command_sequence = 0;            // the last command applied, 0 before any
  bool operator==(const RobotState&) const = default;
};

// Controller → robot: the answer to one RobotState. The robot applies it as the increment of the
// period after that state, or never (docs/protocol.md).
struct RobotCommand {
  static constexpr MessageType kType = MessageType::robot_command;
  std::uint32_t state_sequence = 0;  // the RobotState packet it answers
  plant::AlterCounts counts{};       // counts of the quantum along x, y, z of the cell frame, and of the
                                     // rotation quantum about its z
  bool hold = false;                 // apply nothing this period (counts are zero)
  bool stop = false;                 // stop and report FaultCode::stop_requested (counts are zero)
  bool send_config = false;          // the robot sends a RobotConfig after this
  bool operator==(const RobotCommand&) const = default;
};

// Sensor → controller, every period or faster. The detector's last event is repeated in every
// state, numbered, so a lost packet loses no event.
struct SensorState {
  static constexpr MessageType kType = MessageType::sensor_state;
  std::uint64_t sample_time_ns = 0;  // sensor's CLOCK_MONOTONIC when the belt encoder was read
  std::int64_t belt_counts = 0;
  double resolution = 0.0;               // m of belt per count
  std::uint32_t detections = 0;          // detector events so far; 0: none yet
  std::uint64_t detection_time_ns = 0;   // of the last event (0 when none)
  double detection_belt_position = 0.0;  // m of belt travel at the last event, as the frame trigger counts it
  bool operator==(const SensorState&) const = default;
};

// Text of at most kMaxRefusalDetailBytes bytes of UTF-8, without control characters.
struct RefusalDetail {
  std::array<char, kMaxRefusalDetailBytes> bytes{};  // zero beyond length
  std::uint8_t length = 0;
  // Cut at a character boundary when too long; control characters become spaces.
  static RefusalDetail of(std::string_view text);
  std::string_view view() const { return {bytes.data(), length}; }
  bool operator==(const RefusalDetail&) const = default;
};

// Sensor → controller, once per part: what plant::FrameAnalysis holds, and the refusal's words.
struct PartAnalysis {
  static constexpr MessageType kType = MessageType::part_analysis;
  std::uint32_t detection = 0;  // the detector event (SensorState::detections) the part was seen at
  bool found = false;
  std::array<double, 3> position{};  // m, cell frame: the effector's target at the first frame
  std::int64_t belt_counts = 0;      // belt encoder reading at the first frame
  double theta = 0.0;                // rad
  double symmetry = 0.0;             // rad, theta is modulo this (0: none)
  plant::PartName identity;
  double confidence = 0.0;  // 0..1
  vision::RefusalReason refusal = vision::RefusalReason::no_part;
  std::uint16_t frames = 1;                     // 1..kMaxFrames
  std::array<double, kMaxFrames> processing{};  // s per frame; zero beyond frames
  double matching = 0.0;                        // s, after the last frame
  RefusalDetail refusal_detail;
  bool operator==(const PartAnalysis& other) const;  // by hand: plant::PartName has no ==
};

// Sensor → controller: one 128 × 64 binary frame, for recording or analysis on the controller.
// Row-major, 16 bytes a row; pixel (x, y) is bit x % 8 of byte 16·y + x / 8 (1 = part), the byte
// order of vision::BinaryImage's words.
struct CameraFrame {
  static constexpr MessageType kType = MessageType::camera_frame;
  std::uint32_t detection = 0;
  std::uint16_t index = 0;            // 0-based frame of the part, < kMaxFrames
  std::uint64_t capture_time_ns = 0;  // sensor's CLOCK_MONOTONIC
  std::int64_t belt_counts = 0;       // at the capture
  std::array<std::uint8_t, kFrameBytes> bits{};
  bool operator==(const CameraFrame&) const = default;
};

// Emulator → controller, every fine step before the sensor state: the simulated cell's truth, for
// the controller's record (trace and summary). A real cell sends none; nothing controls with it.
struct CellTruth {
  static constexpr MessageType kType = MessageType::cell_truth;
  std::uint64_t sample_time_ns = 0;     // the cell's CLOCK_MONOTONIC of this step
  double belt_position = 0.0;           // m of true belt travel
  double belt_speed = 0.0;              // m/s
  std::array<double, 3> part_target{};  // m, cell frame: the part's true target point
  std::array<double, 3> effector{};     // m, cell frame: the arm's true tool position
  double part_theta = 0.0;              // rad: the part's true orientation on the belt
  double effector_rotation = 0.0;       // rad: the arm's true tool rotation about the base z
  bool operator==(const CellTruth&) const = default;
};

using Message =
    std::variant<Hello, Bye, RobotConfig, RobotState, RobotCommand, SensorState, PartAnalysis, CameraFrame, CellTruth>;

// The sensor side's message for a part's analysis (processing beyond kMaxFrames entries is cut;
// encode refuses frames outside 1..kMaxFrames), and the controller side's FrameAnalysis from it.
PartAnalysis part_analysis(const plant::FrameAnalysis& analysis, std::string_view refusal_detail,
                           std::uint32_t detection);
plant::FrameAnalysis frame_analysis(const PartAnalysis& message);

}  // namespace workcell::link
