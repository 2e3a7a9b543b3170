// workcell experiment ID [--out DIR] [--json]
#include <fmt/core.h>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "exit_status.hpp"
#include "run_outputs.hpp"
#include "run_record.hpp"
#include "workcell/experiment/experiment.hpp"

namespace workcell::cli {

namespace {

struct ExperimentOptions {
  std::string id;
  std::string out;
  bool json = false;
};

void run_experiment(const ExperimentOptions& o) {
  const auto* entry = experiment::find(o.id);
  if (entry == nullptr) throw std::invalid_argument("unknown experiment " + o.id);
  const auto e = entry->run();
  const auto json = experiment::to_json(e);
  if (!o.out.empty()) {
    const std::filesystem::path dir = o.out;
    std::filesystem::create_directories(dir);
    write_file(dir / "experiment.json", json.dump(2) + "\n");
    write_file(dir / "report.html", experiment::to_html(e));
    write_file(dir / "run.json", run_json({{}, {}, e.inputs}, ExitStatus::ok));
  }
  if (o.json) {
    fmt::print("{}\n", json.dump(2));
  } else {
    fmt::print("{}", experiment::to_text(e));
    if (!o.out.empty()) fmt::print("wrote {}\n", o.out);
  }
}

}  // namespace

void register_experiment_command(CLI::App& app) {
  auto opts = std::make_shared<ExperimentOptions>();
  std::vector<std::string> ids;
  std::string list;
  for (const auto& e : experiment::registry()) {
    ids.push_back(e.id);
    list += fmt::format("\n  {}: {}", e.id, e.description);
  }
  auto* cmd = app.add_subcommand("experiment", "Run a named experiment and print its tables, the thesis's numbers "
                                               "beside the simulated ones. Experiments:" +
                                                   list);
  cmd->add_option("id", opts->id, "The experiment")->required()->check(CLI::IsMember(ids));
  cmd->add_option("--out", opts->out,
                  "Write DIR/experiment.json (the tables as data), DIR/report.html (with figures) and DIR/run.json");
  cmd->add_flag("--json", opts->json, "Print experiment.json instead of the text tables");
  cmd->callback([opts] { run_experiment(*opts); });
}

}  // namespace workcell::cli
