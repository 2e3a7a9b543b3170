// workcell run SCENARIO [--set key=value]... [--placement FILE [--process NAME]] [--cell HOST:PORT] [--out DIR]
//              [--fifo-priority N] [--cpu N]... [--lock-memory] [--stats]
#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "commands.hpp"
#include "exit_status.hpp"
#include "options.hpp"
#include "run_outputs.hpp"
#include "run_record.hpp"
#include "workcell/placement/placement.hpp"
#include "workcell/remote/feedback_host.hpp"
#include "workcell/remote/remote_controller.hpp"
#include "workcell/remote/vision_host.hpp"
#include "workcell/runtime/runtime.hpp"
#include "workcell/sim/realtime.hpp"
#include "workcell/sim/scenario.hpp"

namespace workcell::cli {

namespace {

struct RunOptions {
  std::string scenario;
  std::vector<std::string> overrides;
  std::string out;
  std::string cell;
  std::string placement;
  std::string process;  // run only this process of the placement
  std::string session;  // DDS topics of one run (default: the placement file's name)
  std::uint32_t chaos_packets = 0;
  std::optional<int> fifo_priority;
  std::vector<int> cpus;
  bool lock_memory = false;
  bool stats = false;
  bool quiet = false;
};

// What run.json records: the scenario, its overrides and every other file read, the placement among them.
RunRecord run_record(const RunOptions& o, const sim::Scenario& scenario) {
  RunRecord record{o.scenario, o.overrides, scenario.inputs};
  if (!o.placement.empty()) record.inputs.emplace_back(o.placement);
  return record;
}

double us(std::int64_t ns) { return static_cast<double>(ns) * 1e-3; }

void print_stats(const runtime::RunSnapshot& rt) {
  for (const auto& t : rt.threads) {
    fmt::print("  thread {} every {:.3f} ms: {} releases, {} missed; wake-up latency p50 {:.1f} µs, p99 {:.1f} µs, "
               "max {:.1f} µs\n",
               t.name, static_cast<double>(t.period_ns) * 1e-6, t.releases, t.missed_releases,
               us(t.wake_latency.percentile_ns(0.5)), us(t.wake_latency.percentile_ns(0.99)),
               us(t.wake_latency.max_ns));
    for (const auto& task : t.tasks)
      fmt::print("    {:<14} execution p50 {:.1f} µs, p99 {:.1f} µs, max {:.1f} µs; {} overruns\n", task.name,
                 us(task.execution.percentile_ns(0.5)), us(task.execution.percentile_ns(0.99)),
                 us(task.execution.max_ns), task.overruns);
  }
}

// The scheduling of a thread: the placement's, unless the command line says otherwise.
struct Scheduling {
  std::optional<int> fifo_priority;
  std::vector<int> cpus;
};
Scheduling scheduling(const RunOptions& o, const placement::ThreadPlacement& thread) {
  return {o.fifo_priority ? o.fifo_priority : thread.fifo_priority, o.cpus.empty() ? thread.cpus : o.cpus};
}

nlohmann::ordered_json host_json(const remote::HostReport& r) {
  return {{"releases", r.releases}, {"execution", runtime::to_json(r.execution)}, {"end", r.end}};
}

// What the hosts of the tasks elsewhere that ran on threads of this process reported.
struct HostReports {
  std::optional<remote::HostReport> vision;
  std::optional<remote::FeedbackHostReport> feedback;
};

// Each returns the run's exit status.
ExitStatus run_against_cell(const RunOptions& o, const sim::Scenario& scenario, const std::filesystem::path& dir,
                            const std::string& cell, const Scheduling& link_thread,
                            const std::optional<remote::TasksElsewhere>& elsewhere,
                            const std::function<HostReports()>& finish_elsewhere) {
  remote::RemoteOptions options;
  options.cell = link::LoopbackAddress::parse(cell);
  options.chaos_packets = o.chaos_packets;
  options.elsewhere = elsewhere;
  options.fifo_priority = link_thread.fifo_priority;
  options.cpus = link_thread.cpus;
  const auto result = remote::run_against_cell(scenario, options);
  if (!o.quiet)
    for (const auto& line : result.not_applied) fmt::print("  not applied: {}\n", line);
  const auto hosts = finish_elsewhere();
  const auto& c = result.counters;
  nlohmann::ordered_json j;
  j["format"] = "workcell-runtime-1";
  j["mode"] = "cell link";
  j["cell"] = cell;
  j["robot_states"] = result.states;
  j["commands"] = result.commands;
  j["chaos_packets"] = result.chaos_packets;
  j["resent_commands"] = result.resent_commands;
  j["state_to_command"] = runtime::to_json(result.state_to_command);
  j["link"] = {{"received", c.received},
               {"accepted", c.accepted},
               {"malformed", c.malformed},
               {"bad_checksum", c.bad_checksum},
               {"wrong_version", c.wrong_version},
               {"duplicate", c.duplicate},
               {"out_of_order", c.out_of_order},
               {"late", c.late},
               {"foreign", c.foreign}};
  j["link_lost"] = result.link_lost ? nlohmann::ordered_json(*result.link_lost) : nlohmann::ordered_json(nullptr);
  if (const auto& v = result.vision) {
    j["vision_elsewhere"] = {{"samples_sent", v->samples_sent}, {"awaited", v->awaited}, {"late", v->late}};
    if (hosts.vision) j["vision_elsewhere"]["host"] = host_json(*hosts.vision);
  }
  if (const auto& f = result.feedback) {
    j["feedback_elsewhere"] = {
        {"counters_sent", f->counters_sent}, {"results", f->results}, {"late_results", f->late_results}};
    if (const auto& h = hosts.feedback) {
      j["feedback_elsewhere"]["host"] = host_json(*h);
      j["feedback_elsewhere"]["host"]["status_waits"] = h->status_waits;
      j["feedback_elsewhere"]["host"]["stale_status"] = h->stale_status;
    }
  }
  write_run_outputs(dir, result.run, run_record(o, result.run.scenario), o.quiet, j.dump(2) + "\n");
  if (!o.quiet && o.stats) {
    fmt::print("  state to command: {}\n", j["state_to_command"].dump());
    for (const char* key : {"vision_elsewhere", "feedback_elsewhere"})
      if (j.contains(key)) fmt::print("  {}: {}\n", key, j[key].dump());
  }
  return run_exit_status(result.run.summary);
}

ExitStatus run_in_process(const RunOptions& o, const sim::Scenario& scenario, const std::filesystem::path& dir,
                          const Scheduling& link_thread) {
  sim::RealtimeOptions options;
  options.fifo_priority = link_thread.fifo_priority;
  options.cpus = link_thread.cpus;
  options.lock_memory = o.lock_memory;
  const auto result = sim::run_realtime(scenario, options);
  write_run_outputs(dir, result.run, run_record(o, result.run.scenario), o.quiet,
                    runtime::to_json(result.runtime).dump(2) + "\n");
  if (!o.quiet) {
    // Said once, clearly: what this machine did not allow (CI runs without real-time privileges).
    for (const auto& line : result.runtime.not_applied) fmt::print("  not applied: {}\n", line);
    if (o.stats) print_stats(result.runtime);
  }
  return run_exit_status(result.run.summary);
}

// The arguments that start another process of this run: the same scenario and placement.
std::vector<std::string> process_args(const RunOptions& o, const std::string& process, const std::string& session) {
  std::vector<std::string> args{"run",       o.scenario, "--placement", o.placement,
                                "--process", process,    "--session",   session};
  for (const auto& set : o.overrides) args.insert(args.end(), {"--set", set});
  if (o.quiet) args.emplace_back("--quiet");
  if (o.stats) args.emplace_back("--stats");
  return args;
}

// The host of a task elsewhere on a thread of this process; its report is in once joined.
template <class Report>
class HostThread {
 public:
  template <class Run>
  HostThread(Run run, const remote::HostOptions& options, const std::atomic<bool>& stop)
      : thread_([this, run, options, &stop] { report_ = run(options, &stop); }) {}
  std::optional<Report> join() {
    if (thread_.joinable()) thread_.join();
    return report_;
  }
  ~HostThread() { join(); }

 private:
  std::optional<Report> report_;
  std::thread thread_;
};

remote::HostOptions host_options(const RunOptions& o, const placement::Placement& p,
                                 const placement::ThreadPlacement& thread, const std::string& session) {
  const auto s = scheduling(o, thread);
  return {p.dds_domain, session, s.fifo_priority, s.cpus};
}

void print_host(const RunOptions& o, const char* task, const remote::HostReport& report, const std::string& more) {
  if (o.quiet) return;
  for (const auto& line : report.not_applied) fmt::print("  not applied: {}\n", line);
  fmt::print("{} task ({}): {} releases{}; {}\n", task, o.process, report.releases, more, report.end);
  if (o.stats) fmt::print("  execution: {}\n", runtime::to_json(report.execution).dump());
}

// A process of the placement that is not the link process: its tasks, each on its thread.
ExitStatus run_hosts_process(const RunOptions& o, const sim::Scenario& scenario, const placement::Placement& p,
                             const placement::Layout& layout, std::size_t process, const std::string& session) {
  const bool vision = layout.vision_elsewhere() && layout.vision.process == process;
  const bool feedback = layout.feedback_elsewhere() && layout.feedback->process == process;
  if (!vision && !feedback) {
    if (!o.quiet) fmt::print("process {}: no task of this scenario runs here\n", o.process);
    return ExitStatus::ok;
  }
  const auto& threads = p.processes[process].threads;
  std::atomic<bool> never{false};
  std::optional<HostThread<remote::HostReport>> vision_host;
  if (vision)
    vision_host.emplace([&](const remote::HostOptions& h,
                            const std::atomic<bool>* stop) { return remote::run_vision_host(scenario, h, stop); },
                        host_options(o, p, threads[layout.vision.thread], session), never);
  if (feedback) {
    const auto r = remote::run_feedback_host(scenario, host_options(o, p, threads[layout.feedback->thread], session));
    print_host(o, "feedback", r,
               fmt::format(", {} waited for the cycle's status, {} with an older one", r.status_waits, r.stale_status));
  }
  if (vision_host)
    if (const auto r = vision_host->join()) print_host(o, "vision", *r, "");
  return ExitStatus::ok;
}

ExitStatus run_realtime(const RunOptions& o) {
  const auto scenario = sim::load_scenario(o.scenario, o.overrides);
  const std::filesystem::path dir =
      o.out.empty() ? default_output_directory(scenario.output.directory, o.overrides) : std::filesystem::path(o.out);
  const auto p = o.placement.empty() ? placement::single_thread() : placement::load(o.placement);
  const auto layout = placement::resolve(p, scenario.controller);
  // Processes started by hand meet on the placement's name; those this process starts, on its own.
  std::string session = o.session;
  if (session.empty()) session = o.placement.empty() ? "run" : std::filesystem::path(o.placement).stem().string();
  if (o.session.empty() && o.process.empty()) session += fmt::format("-{}", getpid());
  const auto& link_site = layout.cycle;
  const auto& link_thread = p.processes[link_site.process].threads[link_site.thread];

  if (!o.process.empty()) {  // one process, started by the link process or by hand
    const auto pi = placement::process_index(p, o.process);
    if (pi != link_site.process) return run_hosts_process(o, scenario, p, layout, pi, session);
  }
  check_output_directory(dir);  // before anything runs
  const auto link_scheduling = scheduling(o, link_thread);
  if (!layout.vision_elsewhere() && !layout.feedback_elsewhere()) {
    if (o.cell.empty()) return run_in_process(o, scenario, dir, link_scheduling);
    return run_against_cell(o, scenario, dir, o.cell, link_scheduling, std::nullopt, [] { return HostReports{}; });
  }

  // Tasks away from the link thread: met over DDS, on threads of this process or in processes of
  // their own, started here unless this process was started by hand (--process).
  const remote::TasksElsewhere elsewhere{p.dds_domain, session, layout.vision_elsewhere(), layout.feedback_elsewhere(),
                                         std::chrono::milliseconds(10'000)};
  std::atomic<bool> stop_hosts{false};
  std::optional<HostThread<remote::HostReport>> vision_host;
  std::optional<HostThread<remote::FeedbackHostReport>> feedback_host;
  std::vector<std::size_t> other_processes;
  auto host_here = [&](const placement::Site& site) {
    if (site.process == link_site.process) return true;
    if (std::find(other_processes.begin(), other_processes.end(), site.process) == other_processes.end())
      other_processes.push_back(site.process);
    return false;
  };
  const auto& here = p.processes[link_site.process].threads;
  if (layout.vision_elsewhere() && host_here(layout.vision))
    vision_host.emplace([&](const remote::HostOptions& h,
                            const std::atomic<bool>* stop) { return remote::run_vision_host(scenario, h, stop); },
                        host_options(o, p, here[layout.vision.thread], session), stop_hosts);
  if (layout.feedback_elsewhere() && host_here(*layout.feedback))
    feedback_host.emplace([&](const remote::HostOptions& h,
                              const std::atomic<bool>* stop) { return remote::run_feedback_host(scenario, h, stop); },
                          host_options(o, p, here[layout.feedback->thread], session), stop_hosts);
  std::vector<std::unique_ptr<ChildProcess>> children;
  if (o.process.empty())
    for (const auto pi : other_processes) {
      const auto& name = p.processes[pi].name;
      children.push_back(std::make_unique<ChildProcess>(name, process_args(o, name, session), false));
    }
  // Without --cell, the simulated cell runs behind the links in a process of its own. It stands for
  // the robot's own controller, which no load on this host delays: above the link thread's
  // priority, where permitted.
  std::string cell = o.cell;
  if (cell.empty()) {
    std::vector<std::string> args{"cell", "serve", o.scenario, "--listen", "127.0.0.1:0", "--fifo-priority", "85"};
    for (const auto& set : o.overrides) args.insert(args.end(), {"--set", set});
    children.push_back(std::make_unique<ChildProcess>("cell emulator", args, true));
    const auto port = children.back()->read_until(std::regex("listening on (127\\.0\\.0\\.1:[0-9]+)"),
                                                  std::chrono::milliseconds(10'000));
    if (!port) throw std::runtime_error("the cell emulator did not start: " + children.back()->output());
    cell = *port;
  }
  // After the run the hosts and the children end by themselves (the cell on the controller's bye,
  // the hosts when their samples stop and are processed); after a failure they are given no time.
  auto finish = [&](std::chrono::milliseconds limit) {
    if (limit.count() == 0) stop_hosts = true;
    HostReports reports;
    if (vision_host) reports.vision = vision_host->join();
    if (feedback_host) reports.feedback = feedback_host->join();
    for (auto& child : children) {
      const auto status = child->wait(limit);
      if (status != 0 && !o.quiet)
        fmt::print("  the {} process ended {}\n", child->name(),
                   status ? fmt::format("with status {}", *status) : std::string("by a signal"));
    }
    return reports;
  };
  try {
    return run_against_cell(o, scenario, dir, cell, link_scheduling, elsewhere,
                            [&] { return finish(std::chrono::milliseconds(10'000)); });
  } catch (...) {
    finish(std::chrono::milliseconds(0));
    throw;
  }
}
}  // namespace

void register_run_command(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand(
      "run", "Run the controller in real time: against a cell emulator (--cell), or by default against the simulated "
             "cell stepped in real time in this process");
  cmd->add_option("scenario", opts->scenario, "Scenario file (TOML)")->required();
  add_overrides_option(cmd, opts->overrides);
  cmd->add_option("--out", opts->out,
                  "Output directory (default: the scenario's output.directory, +HASH of the overrides with --set)");
  cmd->add_option("--placement", opts->placement,
                  "Placement file (TOML): the processes and threads the tasks run on (docs/runtime.md); default: "
                  "every task on one thread");
  cmd->add_option("--process", opts->process,
                  "Run only this process of the placement (the others are started by hand, e.g. on other machines)");
  cmd->add_option("--session", opts->session,
                  "Name of this run on the DDS domain, the same for all its processes (default: the placement "
                  "file's name)");
  cmd->add_option("--cell", opts->cell, "127.0.0.1:PORT of a cell emulator (workcell cell serve) to run against");
  cmd->add_option("--chaos-packets", opts->chaos_packets,
                  "With --cell: also send this many bad packets (replayed, reordered, corrupted, truncated, other "
                  "version) beside the commands, to test the cell's guard");
  cmd->add_option("--fifo-priority", opts->fifo_priority,
                  "SCHED_FIFO priority 1-99 of the link thread, where permitted (overrides the placement)")
      ->check(CLI::Range(1, 99));
  cmd->add_option("--cpu", opts->cpus, "Pin the link thread to this CPU (repeatable; overrides the placement)");
  cmd->add_flag("--lock-memory", opts->lock_memory, "Lock the process's memory (mlockall, where permitted)");
  cmd->add_flag("--stats", opts->stats, "Print the per-task statistics of runtime.json");
  cmd->add_flag("--quiet", opts->quiet, "Print nothing on success");
  // Anything but a cycle that met its tolerances is said by the exit status too (docs/formats.md).
  cmd->callback([opts] { exit_with(run_realtime(*opts)); });
}

}  // namespace workcell::cli
