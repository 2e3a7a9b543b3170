#include "workcell/placement/placement.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "workcell/config/reader.hpp"

namespace workcell::placement {

namespace {

constexpr int kMaxCpu = 1023;  // CPU_SETSIZE - 1

Placement read(config::Document doc) {
  Placement p;
  p.source = doc.source_name();
  auto root = doc.root();
  if (auto dds = root.optional_table("dds"))
    p.dds_domain = static_cast<std::uint32_t>(dds->integer_or("domain_id", 0, 0, 230));  // dds::kMaxDomainId
  auto processes = root.tables("process");
  if (processes.empty()) root.fail("process", "missing; expected one or more [[process]] tables");
  std::map<std::string, int> process_names, thread_names;
  for (auto& pt : processes) {
    ProcessPlacement process{pt.string("name"), pt.line_of("name"), {}};
    if (!process.name.empty() && !process_names.emplace(process.name, process.line).second)
      pt.fail("name", fmt::format("process \"{}\" is declared twice (first on line {})", process.name,
                                  process_names[process.name]));
    auto threads = pt.tables("thread");
    if (threads.empty()) pt.fail("thread", "missing; a process has one or more [[process.thread]] tables");
    for (auto& tt : threads) {
      ThreadPlacement thread;
      thread.name = tt.string("name");
      thread.line = tt.line_of("tasks");
      thread.tasks = tt.strings("tasks");
      if (const auto period = tt.optional_number("period_ms", config::Range::above(0.0), "ms"))
        thread.period = *period * 1e-3;
      thread.period_line = tt.line_of("period_ms");
      if (tt.has("fifo_priority")) thread.fifo_priority = static_cast<int>(tt.integer("fifo_priority", 1, 99));
      if (const auto cpus = tt.optional_numbers("cpus", 0, config::Range::between(0, kMaxCpu))) {
        for (const double c : *cpus) {
          if (c != std::floor(c)) tt.fail("cpus", fmt::format("CPU numbers are whole numbers (got {})", c));
          thread.cpus.push_back(static_cast<int>(c));
        }
      }
      const std::string qualified = process.name + "/" + thread.name;
      if (!thread.name.empty() && !thread_names.emplace(qualified, tt.line_of("name")).second)
        tt.fail("name", fmt::format("thread \"{}\" is declared twice in process \"{}\" (first on line {})", thread.name,
                                    process.name, thread_names[qualified]));
      process.threads.push_back(std::move(thread));
    }
    p.processes.push_back(std::move(process));
  }
  doc.finish();
  return p;
}

}  // namespace

Placement single_thread() {
  Placement p;
  p.processes.push_back({"controller", 0, {{"link", {"vision", "cycle", "feedback"}, {}, {}, {}, 0, 0}}});
  return p;
}

Placement load(const std::filesystem::path& file) { return read(config::Document::from_file(file)); }

Placement parse(std::string_view text, std::string source_name) {
  return read(config::Document::from_string(text, std::move(source_name)));
}

Layout resolve(const Placement& placement, const control::ControllerConfig& controller) {
  struct Wanted {
    std::string_view name;
    bool present;
    double period;  // s; 0: released with the sensor states (the vision task)
    std::optional<Site> site;
    int line = 0;
  };
  Wanted wanted[] = {{"vision", true, 0.0, {}},
                     {"cycle", true, controller.timing.sample_period, {}},
                     {"feedback",
                      controller.feedback.has_value(),
                      controller.feedback ? controller.feedback->sample_period : 0.0,
                      {}}};
  std::vector<config::Issue> issues;
  auto fail = [&](int line, std::string key, std::string message) {
    issues.push_back({placement.source, line, std::move(key), std::move(message)});
  };
  for (std::size_t pi = 0; pi < placement.processes.size(); ++pi) {
    const auto& process = placement.processes[pi];
    for (std::size_t ti = 0; ti < process.threads.size(); ++ti) {
      const auto& thread = process.threads[ti];
      const std::string key = fmt::format("process[{}].thread[{}].tasks", pi, ti);
      for (const auto& name : thread.tasks) {
        auto* w = std::find_if(std::begin(wanted), std::end(wanted), [&](const Wanted& x) { return x.name == name; });
        if (w == std::end(wanted)) {
          fail(thread.line, key,
               fmt::format("unknown task \"{}\"; the controller's tasks are vision, cycle, feedback", name));
          continue;
        }
        if (w->site) {
          fail(thread.line, key, fmt::format("task \"{}\" is placed twice (first on line {})", name, w->line));
          continue;
        }
        w->site = Site{pi, ti};
        w->line = thread.line;
        if (w->present && thread.period && w->period > 0.0 && std::abs(*thread.period - w->period) > 1e-9)
          fail(thread.period_line, fmt::format("process[{}].thread[{}].period_ms", pi, ti),
               fmt::format("{:g} ms is not the period of task \"{}\" ({:g} ms, from the scenario); leave "
                           "period_ms out to take the tasks' period",
                           *thread.period * 1e3, name, w->period * 1e3));
      }
    }
  }
  for (const auto& w : wanted)
    if (w.present && !w.site) fail(0, "process", fmt::format("task \"{}\" is not placed on any thread", w.name));
  Layout layout;
  if (issues.empty()) {
    layout.vision = *wanted[0].site;
    layout.cycle = *wanted[1].site;
    if (wanted[2].present) layout.feedback = wanted[2].site;
    if (layout.vision_elsewhere() && layout.feedback_elsewhere() && layout.vision == *layout.feedback)
      fail(wanted[0].line, fmt::format("process[{}].thread[{}].tasks", layout.vision.process, layout.vision.thread),
           "tasks \"vision\" and \"feedback\" away from the thread of \"cycle\" need a thread each: each is "
           "released by its own samples from the link thread (docs/runtime.md)");
  }
  if (!issues.empty()) throw config::Error(std::move(issues));
  return layout;
}

std::size_t process_index(const Placement& placement, const std::string& name) {
  std::string names;
  for (std::size_t i = 0; i < placement.processes.size(); ++i) {
    if (placement.processes[i].name == name) return i;
    names += (names.empty() ? "" : ", ") + placement.processes[i].name;
  }
  throw std::invalid_argument(fmt::format("{}: no process \"{}\" (its processes: {})", placement.source, name, names));
}

}  // namespace workcell::placement
