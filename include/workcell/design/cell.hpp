#pragma once
// A workcell as its designer describes it (appendix J): conveyor, camera station and image
// analysis, the robot's home and speeds, the working envelope and the control scheme. The cell
// frame is the robot base frame (x downstream). A cell file is TOML in a simulator scenario's keys
// and units, so every scenario is a cell file (docs/design.md).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "workcell/geometry/vector.hpp"

namespace workcell::sim {
struct Scenario;
}

namespace workcell::design {

// Appendix J, 3.1–3.3: where the robot waits for the part.
enum class Scheme {
  home = 1,              // at home; intercept once the analysis is done
  waiting_position = 2,  // at the detection, move to a waiting position; intercept from there
  upstream_limit = 3,    // wait at the upstream limit of the envelope, and return there after each cycle
};
const char* to_string(Scheme scheme);

struct VisionTiming {
  int frames = 1;                        // N_f
  double frame_length = 0.046;           // m of belt between frames
  double transfer_time = 0.0;            // exposure and transfer of one frame, s
  double analysis_time_per_frame = 0.0;  // T_p1, s
  double matching_time = 0.0;            // once the last frame is analysed, s
};

// Detection to the analysis result, t_im: frame i is captured i·l_f/V_c after the detection,
// reaches the host transfer_time later, and is analysed when the previous one is done. With no
// transfer and matching time and analysis slower than the frame rate it is the paper's T_p1·N_f.
double analysis_time(const VisionTiming& vision, double belt_speed);

// The robot controller's delays (4.2); the paper's model has none (all zero). With them the
// controller acts at its first sample after an event (the detection, the analysis result), the
// effector follows τd later, and a straight interception ends on a sample (its time rounded up to τs).
struct ControllerDelays {
  double sample_period = 0.0;      // τs, s
  double preparatory_delay = 0.0;  // τd, s
  double detection_phase = 0.0;    // time from the controller's last sample to the detection, s
};

struct Cell {
  std::string name, description, source;
  std::vector<std::filesystem::path> inputs;  // the parts library, when the cell reads it (run.json)
  double belt_speed = 0.3;                    // V_c, m/s
  double camera_x = -0.79;                    // m, the camera station's line
  double part_offset = 0.0;  // m, the part's target point downstream of the station line at the detection
  VisionTiming vision;
  Vec3 home = Vec3(0.21, 0.3, -0.1);  // m
  double target_y = 0.3;              // the effector's target on the part: across the belt, m
  double target_z = -0.1;             // and its height, m
  double approach_height = 0.0;       // z_m: the interception ends this far above the target (0: at it)
  double approach_speed = 0.0;        // v_z2, the descent to the target while synchronised, m/s
  double robot_speed = 0.6;           // V_r during the interception, m/s
  double return_speed = 0.2;          // point-to-point moves (return, go to the waiting position), m/s
  double return_acceleration = 1.0;   // m/s²
  double upstream_limit = -0.62;      // m, cell-frame x of the working envelope's limits
  double downstream_limit = 0.61;
  Scheme scheme = Scheme::home;
  std::optional<double> waiting_fraction;  // scheme 2/3: waiting position as d/D from the camera...
  std::optional<double> waiting_x;         // ...or as cell-frame x
  ControllerDelays controller;
  double optimal_tolerance = 0.01;  // m: |D − D*| within this is "optimal"

  double distance() const { return home.x() - camera_x; }  // D
  // Where schemes 2 and 3 wait (home's y and z): waiting_x, or d/D, or by default D/3 from the
  // camera (scheme 2) and the upstream limit (scheme 3), as the simulator's supervisor does.
  Vec3 waiting_position() const;
  // Where the robot rests between parts: the waiting position for scheme 3, home otherwise.
  Vec3 rest_position() const;
};

// The same cell with the camera at distance D upstream of home; the robot, its envelope and a
// waiting position given as x stay where they are in the robot frame.
Cell with_distance(Cell cell, double distance);

// Reads and checks a cell file (or a scenario: the keys of the run it also has are accepted unused);
// throws config::Error listing every problem with file, line and key, unknown keys included.
Cell load_cell(const std::filesystem::path& file);
Cell parse_cell(std::string_view text, const std::string& source_name);

// The cell a simulator scenario describes, with the delays of its motion controller. Only the
// minimum-time path model with compensated delays behaves as this model says.
Cell cell_from_scenario(const sim::Scenario& scenario);

}  // namespace workcell::design
