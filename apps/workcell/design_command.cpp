// workcell design CELL.toml [--json] [--spacing MM] [--sweep --out DIR]; a scenario is a cell file too.
#include <fmt/core.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

#include "commands.hpp"
#include "exit_status.hpp"
#include "run_outputs.hpp"
#include "run_record.hpp"
#include "workcell/design/report.hpp"
#include "workcell/geometry/units.hpp"

namespace workcell::cli {

namespace {

struct DesignOptions {
  std::string cell;
  bool json = false;
  bool sweep = false;
  std::string out;
  std::optional<double> spacing_mm;
};

// Parts on a belt are at least a millimetre and at most 100 m apart; nan, inf and 0 are refused.
constexpr double kMinSpacingMm = 1, kMaxSpacingMm = 1e5;
const CLI::Validator kSpacing(
    [](std::string& text) -> std::string {
      double v = std::nan("");
      try {
        std::size_t used = 0;
        v = std::stod(text, &used);
        if (used != text.size()) v = std::nan("");
      } catch (const std::exception&) {
      }
      if (std::isfinite(v) && v >= kMinSpacingMm && v <= kMaxSpacingMm) return {};
      return fmt::format("expected a spacing in [{:g}, {:g}] mm, got {}", kMinSpacingMm, kMaxSpacingMm, text);
    },
    "MM");

void run_design(const DesignOptions& o) {
  const auto cell = design::load_cell(o.cell);
  const auto report = design::make_report(cell, o.spacing_mm ? std::optional(*o.spacing_mm * units::mm) : std::nullopt);
  // An infeasible cell is an answer, not an error: it is printed, and the exit status says so.
  const auto status = report.design.verdict == design::Verdict::infeasible ? ExitStatus::refused : ExitStatus::ok;
  if (o.sweep) {
    const std::filesystem::path dir = o.out;
    std::filesystem::create_directories(dir);
    write_file(dir / "design.html", design::sweep_html(report));
    write_file(dir / "run.json", run_json({o.cell, {}, cell.inputs}, status));
  }
  if (o.json)
    fmt::print("{}\n", design::to_json(report).dump(2));
  else
    fmt::print("{}", design::to_text(report));
  if (o.sweep && !o.json) fmt::print("  wrote {}\n", (std::filesystem::path(o.out) / "design.html").string());
  std::fflush(stdout);
  exit_with(status);
}

}  // namespace

void register_design_command(CLI::App& app) {
  auto opts = std::make_shared<DesignOptions>();
  auto* cmd = app.add_subcommand(
      "design", "Design a cell (appendix J): intercept and productive time, idle time, the optimal camera-robot "
                "distance D* and the verdict; exit status 5 when the cell has no solution");
  cmd->add_option("cell", opts->cell, "Cell file or scenario (TOML, docs/design.md)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", opts->json, "Print JSON instead of text");
  cmd->add_option("--spacing", opts->spacing_mm, "Rate a stream of parts this far apart on the belt (mm)")
      ->check(kSpacing);
  auto* out = cmd->add_option("--out", opts->out, "Directory for design.html (with --sweep)");
  cmd->add_flag("--sweep", opts->sweep,
                "Write the sweep report with the paper's figures to DIR/design.html (and DIR/run.json)")
      ->needs(out);
  cmd->callback([opts] { run_design(*opts); });
}

}  // namespace workcell::cli
