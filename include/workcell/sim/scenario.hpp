#pragma once
// A scenario describes one cell and one run: the controller's configuration (what it believes and
// decides: path model, assumed delays, envelope, supervisor, feedback) apart from the plant's (what
// the cell really is: conveyor, encoder, camera station, workpiece, arm, motion controller), the
// simulation's step, and the outputs. Files are TOML with units in the key
// names (docs/scenario.md); everything is checked before anything is simulated.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "workcell/cell/conveyor.hpp"
#include "workcell/cell/drift.hpp"
#include "workcell/cell/workpiece.hpp"
#include "workcell/control/controller.hpp"
#include "workcell/plant/arm_factory.hpp"
#include "workcell/plant/motion_controller.hpp"
#include "workcell/vision/parts.hpp"
#include "workcell/vision/station.hpp"
#include "workcell/vision/wrist_camera.hpp"

namespace workcell::sim {

// The camera station as it really is. The controller knows the frame length and transfer time as
// its own copy (control::VisionTaskConfig).
struct CameraStationConfig {
  double station_x = -0.79;          // m, cell-frame x of the camera window's centre line
  double frame_length = 0.046;       // m of belt travel per frame (l_f)
  double detector_offset = 0.018;    // m, detector barrier downstream of the station line (window edge: +23 mm)
  double transfer_overhead = 0.014;  // t_it: exposure + transmission per frame, s (Idetix; MicronEye 0.075)
};

// What the camera station's analysis is: the true pose plus noise with modelled timing, or frames
// rendered from the parts library and analysed by the vision module.
enum class VisionSource { ground_truth, camera };

struct GroundTruthVisionConfig {
  double processing_per_frame = 0.0293;  // t_im: analysis time per frame, s
  double matching_time = 0.015;          // orientation matching once the last frame is in, s
  double position_noise = 0.0;           // 1-sigma error of the centroid, m (each axis)
  double orientation_noise = 0.0;        // 1-sigma, rad
  std::uint64_t seed = 1;
};

// The simulated cell as it really is: what the controller does not decide.
struct PlantConfig {
  cell::ConveyorConfig conveyor;
  double encoder_resolution = 1e-4;  // m per count, as the encoder reports it
  double encoder_scale_error = 0.0;  // the true travel per count is resolution·(1 + this)
  CameraStationConfig camera;
  VisionSource vision_source = VisionSource::ground_truth;
  GroundTruthVisionConfig vision;
  std::shared_ptr<const vision::StationConfig> station;
  std::shared_ptr<const vision::PartsLibrary> parts;
  cell::WorkpieceConfig workpiece;
  plant::ArmConfig arm;
  plant::MotionControllerConfig motion_controller;  // the robot's own controller
  double encoder_delay = 0.0;   // s the joint counters reach the controller late (transfer + computation)
  cell::PartDriftConfig drift;  // the part's drift relative to the belt (appendix I)
  std::optional<vision::WristCameraConfig> wrist_camera;  // absent: no camera on the wrist
};

struct SimulationConfig {
  double fine_step = 0.001;  // target plant time step, s; the used one divides τs exactly
  double max_time = 60.0;    // s
  // What "ok" means (docs/formats.md, "status"): the effector within this of the planned
  // interception point when it reaches it, and |e| within sync_tolerance after settling.
  double interception_tolerance = 0.005;  // m
  double sync_tolerance = 0.002;          // m
  // A run larger than these is refused before it starts (docs/scenario.md, "The size of a run").
  std::int64_t max_fine_steps = 10'000'000;
  double max_memory_mb = 256;
};

struct OutputConfig {
  std::string directory = "out";
  bool html_report = true;
  double settling_time = 0.5;  // s after synchronisation start before the error statistics begin
  // The trace keeps at most this many rows: past it, every second row is dropped and only every
  // second sample is kept from then on (docs/formats.md, trace.csv).
  std::int64_t trace_rows = 32768;
};

// The controller starts with the robot at its home: the plant's arm starts there.
struct Scenario {
  std::string name;
  std::string source;  // file it came from
  // Every other file the reader read, in the order first read, each once: the robot files and
  // the parts library as resolved (run.json hashes them, docs/cli.md#runjson).
  std::vector<std::filesystem::path> inputs;
  std::string description;
  control::ControllerConfig controller;
  PlantConfig plant;
  SimulationConfig simulation;
  OutputConfig output;
};

// What a run may need at most: it is refused beyond simulation.max_fine_steps or max_memory_mb.
struct RunSize {
  double fine_step = 0;         // s, the one used: τs / round(τs / motion_controller.fine_step_ms)
  std::int64_t fine_steps = 0;  // max_time_s over the fine step
  std::int64_t samples = 0;     // max_time_s over τs
  double memory_mb = 0;         // the record's estimate: the trace (at most output.trace_rows rows) and the counters
};
RunSize estimate_run_size(const Scenario& scenario);

// Every problem of the controller's and the plant's structs, keyed by scenario key (line 0): what
// experiments and tuning check after editing a scenario.
std::vector<config::Issue> validate(const Scenario& scenario);

// Reads and checks a scenario; `overrides` are "dotted.key=value" (the CLI's --set). Throws
// config::Error listing every problem with file, line and key.
Scenario load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});
Scenario parse_scenario(std::string_view text, const std::string& source_name,
                        const std::vector<std::string>& overrides = {});

}  // namespace workcell::sim
