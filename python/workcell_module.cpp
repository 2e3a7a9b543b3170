// The Python module `workcell`: the library's own calls behind the CLI's commands, with no
// subprocess (docs/python.md). Answers come as the CLI prints or writes them (summary.json, the
// JSON of robot fk/ik, vision analyze, design --json), as dicts; the trace's columns as NumPy arrays.
#include <dlfcn.h>
#include <fmt/core.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "workcell/config/data_directory.hpp"
#include "workcell/config/reader.hpp"
#include "workcell/design/report.hpp"
#include "workcell/geometry/units.hpp"
#include "workcell/robot/answers.hpp"
#include "workcell/robot/dynamics.hpp"
#include "workcell/robot/kinematics.hpp"
#include "workcell/robot/model.hpp"
#include "workcell/sim/output.hpp"
#include "workcell/sim/scenario.hpp"
#include "workcell/sim/simulation.hpp"
#include "workcell/vision/answers.hpp"
#include "workcell/vision/parts.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace workcell::python {

namespace {

// JSON into Python's own objects, through its json module: the dict equals json.load of the file
// the CLI writes, keys in the same order.
py::object to_python(const nlohmann::ordered_json& j) { return py::module_::import("json").attr("loads")(j.dump()); }
py::object to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

// The data directory as the CLI finds it from its own binary, found from this module's file: the
// install layout (the module in PYTHON_DIR, the data in share/workcell, both under the prefix),
// else the build tree's marker beside the module. $WORKCELL_DATA_DIR, when set, is left to win.
void find_data_directory_beside_module() {
  const char* variable = std::getenv(config::kDataDirectoryVariable);
  if (variable != nullptr && *variable != '\0') return;
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&find_data_directory_beside_module), &info) == 0 || info.dli_fname == nullptr)
    return;
  const fs::path module_dir = fs::absolute(info.dli_fname).parent_path();
  std::error_code ec;
  const auto installed = (module_dir / WORKCELL_PYTHON_DATA_DIR).lexically_normal();
  if (fs::is_directory(installed, ec)) return config::set_data_directory_option(installed);
  std::ifstream marker(module_dir / config::kBuildTreeMarker);
  std::string source_tree;
  if (std::getline(marker, source_tree) && fs::is_directory(source_tree, ec))
    config::set_data_directory_option(source_tree);
}

// A 6x6 matrix as a NumPy array (rows, columns), or a list of rows without NumPy.
py::object matrix(const robot::Mat6& m) {
  py::list rows;
  for (int r = 0; r < 6; ++r) {
    py::list row;
    for (int c = 0; c < 6; ++c) row.append(m(r, c));
    rows.append(row);
  }
  try {
    return py::module_::import("numpy").attr("array")(rows);
  } catch (const py::error_already_set&) {
    return rows;
  }
}

// Each column of the trace by name: time_s and phase first, then trace.columns (docs/formats.md),
// in their units, at full precision (trace.csv rounds them to 4 decimals).
py::dict trace_columns(const sim::Trace& trace) {
  std::optional<py::module_> numpy;
  try {
    numpy = py::module_::import("numpy");
  } catch (const py::error_already_set&) {  // without NumPy: lists
  }
  const auto n = trace.rows.size();
  const auto column = [&](auto value_of) -> py::object {
    std::vector<double> values(n);
    for (std::size_t i = 0; i < n; ++i) values[i] = value_of(trace.rows[i]);
    if (numpy) return py::array_t<double>(static_cast<py::ssize_t>(n), values.data());
    return py::cast(values);
  };
  py::dict out;
  out["time_s"] = column([](const sim::Trace::Row& r) { return r.time; });
  py::list phase;
  for (const auto& r : trace.rows) phase.append(r.phase);
  out["phase"] = phase;
  for (std::size_t c = 0; c < trace.columns.size(); ++c)
    out[py::str(trace.columns[c])] = column([c](const sim::Trace::Row& r) { return r.values[c]; });
  return out;
}

robot::Kinematics kinematics(const std::string& model) {
  return robot::Kinematics(robot::load_robot(robot::resolve_robot(model)));
}

// Joint angles, positions and angles in degrees, checked as six (or three) numbers.
template <std::size_t N>
std::array<double, N> numbers(const std::vector<double>& v, const char* what) {
  if (v.size() != N) throw std::invalid_argument(fmt::format("{}: expected {} numbers, got {}", what, N, v.size()));
  std::array<double, N> out{};
  std::copy(v.begin(), v.end(), out.begin());
  return out;
}

robot::Joints joints(const std::vector<double>& values, const char* what, double scale = 1.0) {
  const auto v = numbers<robot::kJoints>(values, what);
  robot::Joints q;
  for (int i = 0; i < robot::kJoints; ++i) q[i] = v[static_cast<std::size_t>(i)] * scale;
  return q;
}

py::object fk(const std::string& model, const std::vector<double>& q_deg) {
  return to_python(robot::pose_json(kinematics(model).forward(joints(q_deg, "q_deg", units::deg))));
}

// The tool frame origin's velocity (m/s, first three rows) and angular velocity (rad/s) in the
// base frame per joint rate (rad/s): SI, as the library computes it.
py::object jacobian(const std::string& model, const std::vector<double>& q_deg) {
  return matrix(kinematics(model).jacobian(joints(q_deg, "q_deg", units::deg)));
}

robot::Dynamics dynamics_of(const std::string& model, double gravity_m_s2, double payload_kg, bool motor_inertia,
                            bool friction) {
  robot::DynamicsOptions options;
  options.gravity = gravity_m_s2;
  options.payload.mass = payload_kg;  // a point mass at the tool frame's origin
  options.motor_inertia = motor_inertia;
  options.friction = friction;
  return robot::Dynamics(robot::load_robot(robot::resolve_robot(model)), options);
}

// M(q) in kg·m², with G² Jm on the diagonal when motor_inertia.
py::object inertia(const std::string& model, const std::vector<double>& q_deg, double payload_kg, bool motor_inertia) {
  return matrix(dynamics_of(model, 0.0, payload_kg, motor_inertia, false).inertia(joints(q_deg, "q_deg", units::deg)));
}

// Joint velocities and accelerations in rad/s and rad/s², as the CLI's --qd-rad-s and --qdd-rad-s2.
py::object rne(const std::string& model, const std::vector<double>& q_deg, const std::vector<double>& qd_rad_s,
               const std::vector<double>& qdd_rad_s2, double gravity_m_s2, double payload_kg, bool motor_inertia,
               bool friction) {
  const auto dynamics = dynamics_of(model, gravity_m_s2, payload_kg, motor_inertia, friction);
  const auto tau = dynamics.inverse(joints(q_deg, "q_deg", units::deg), joints(qd_rad_s, "qd_rad_s"),
                                    joints(qdd_rad_s2, "qdd_rad_s2"));
  return to_python(nlohmann::json{{"torque_nm", robot::vector_json(tau)}});
}

py::object ik(const std::string& model, const std::vector<double>& position_mm, const std::vector<double>& rpy_deg,
              const std::string& config) {
  const auto xyz = numbers<3>(position_mm, "position_mm");
  const auto rpy = numbers<3>(rpy_deg, "rpy_deg");
  const auto target =
      robot::Pose::from_xyz_rpy(Vec3(xyz[0], xyz[1], xyz[2]) * units::mm, Vec3(rpy[0], rpy[1], rpy[2]) * units::deg);
  return to_python(robot::ik_json(kinematics(model).inverse(target), robot::ConfigurationFilter::parse(config)));
}

py::object design_cell(const fs::path& cell, std::optional<double> spacing_mm) {
  const auto report =
      design::make_report(design::load_cell(cell), spacing_mm ? std::optional(*spacing_mm * units::mm) : std::nullopt);
  return to_python(design::to_json(report));
}

vision::PartsLibrary parts_library(const std::optional<fs::path>& file) {
  return vision::PartsLibrary::load(file ? *file : vision::PartsLibrary::default_file());
}

vision::AnalysisConfig analysis_config(const std::string& method) {
  vision::AnalysisConfig config;
  config.method = vision::parse_method(method);
  return config;
}

// An image file (PGM or PNG), or a 2-D array of 8-bit grey levels (rows, columns).
vision::GreyImage grey_image(const py::object& image) {
  if (py::isinstance<py::str>(image) || py::hasattr(image, "__fspath__"))
    return vision::read_grey_image(py::cast<fs::path>(image));
  const auto a = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(image);
  if (!a || a.ndim() != 2) throw std::invalid_argument("image: expected a file name or a 2-D array of grey levels");
  vision::GreyImage grey{static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)), {}};
  grey.pixels.assign(a.data(), a.data() + a.size());
  return grey;
}

py::object analyze_image(const py::object& image, const std::vector<double>& mm_per_px, int threshold,
                         const std::string& method, bool part_is_bright, const std::optional<fs::path>& parts) {
  const auto pixel = vision::checked_pixel_size(mm_per_px, "mm_per_px");
  const auto grey = grey_image(image);
  auto out = vision::analysis_json(vision::analyze_grey_image(grey, pixel, threshold, part_is_bright,
                                                              parts_library(parts), analysis_config(method)));
  out["size_px"] = {grey.width, grey.height};
  return to_python(out);
}

struct Run {
  sim::RunResult result;
  py::object summary() const { return to_python(sim::summary_json(result)); }
};

}  // namespace

}  // namespace workcell::python

PYBIND11_MODULE(workcell, m) {
  using namespace workcell;
  using namespace workcell::python;
  m.doc() = "workcell: simulate, design and analyse a vision-guided robot cell that tracks a conveyor (docs/python.md)";
  find_data_directory_beside_module();

  // A refused scenario, cell, robot file or parts library: the message is the CLI's, one
  // "file:line: key: message" per problem.
  py::register_exception<config::Error>(m, "InputError", PyExc_ValueError);

  m.def("set_data_directory", &config::set_data_directory_option, py::arg("path"),
        "Use this folder's robots/ and data/ (the CLI's --data-dir)");
  m.def(
      "data_directory", [] { return config::data_directory().path; }, "The folder robots and parts are read from");

  py::class_<sim::Scenario>(m, "Scenario", "A scenario file read and checked (docs/scenario.md)")
      .def_readonly("name", &sim::Scenario::name)
      .def_readonly("source", &sim::Scenario::source)
      .def_readonly("description", &sim::Scenario::description)
      .def_readonly("inputs", &sim::Scenario::inputs, "The other files read: robot files, parts library")
      .def_property_readonly("output_directory", [](const sim::Scenario& s) { return s.output.directory; })
      .def("__repr__",
           [](const sim::Scenario& s) { return "<workcell.Scenario " + s.name + " from " + s.source + ">"; });
  m.def(
      "load_scenario",
      [](const fs::path& file, const std::vector<std::string>& overrides) {
        return sim::load_scenario(file, overrides);
      },
      py::arg("file"), py::arg("overrides") = std::vector<std::string>{},
      "Read a scenario with overrides \"dotted.key=value\" (the CLI's --set); raises InputError naming the file, "
      "line and key of every problem");

  py::class_<Run>(m, "Run", "One simulated cycle")
      .def_property_readonly("summary", &Run::summary, "summary.json's content, as a dict")
      .def_property_readonly(
          "status", [](const Run& r) { return r.result.summary.status; }, "ok, degraded, failed, refused, …")
      .def_property_readonly(
          "trace", [](const Run& r) { return trace_columns(r.result.trace); },
          "The trace's columns by name (docs/formats.md): NumPy arrays, or lists without NumPy; phase as strings")
      .def_property_readonly("scenario", [](const Run& r) { return r.result.scenario; });
  m.def(
      "simulate",
      [](const sim::Scenario& s) {
        const py::gil_scoped_release free;  // a run holds nothing of Python's
        return Run{sim::simulate(s)};
      },
      py::arg("scenario"), "Simulate one operating cycle (workcell simulate, without writing files)");

  m.def("fk", &fk, py::arg("model"), py::arg("q_deg"),
        "Forward kinematics (workcell robot fk): {position_mm, rotation} of the tool in the base frame");
  m.def("rne", &rne, py::arg("model"), py::arg("q_deg"), py::arg("qd_rad_s"), py::arg("qdd_rad_s2"),
        py::arg("gravity_m_s2") = 9.81, py::arg("payload_kg") = 0.0, py::arg("motor_inertia") = true,
        py::arg("friction") = true, "Inverse dynamics (workcell robot rne): {torque_nm}");
  m.def("jacobian", &jacobian, py::arg("model"), py::arg("q_deg"),
        "The 6x6 Jacobian: rows (v in m/s, ω in rad/s) of the tool frame origin in the base frame, per joint rad/s");
  m.def("inertia", &inertia, py::arg("model"), py::arg("q_deg"), py::arg("payload_kg") = 0.0,
        py::arg("motor_inertia") = true, "The joint-space inertia matrix M(q), 6x6, in kg·m²");
  m.def("ik", &ik, py::arg("model"), py::arg("position_mm"), py::arg("rpy_deg"), py::arg("config") = "",
        "Inverse kinematics (workcell robot ik): {solutions: [{config, q_deg, within_limits, singularity}], failure}");
  m.def("design", &design_cell, py::arg("cell"), py::arg("spacing_mm") = py::none(),
        "The design of a cell or scenario file (appendix J; workcell design --json), as a dict");
  m.def("analyze_image", &analyze_image, py::arg("image"), py::arg("mm_per_px"), py::arg("threshold") = 128,
        py::arg("method") = "fit", py::arg("part_is_bright") = false, py::arg("parts") = py::none(),
        "Find the parts in an image file or a 2-D uint8 array (workcell vision analyze), as a dict");
}
