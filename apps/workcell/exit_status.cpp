#include "exit_status.hpp"

#include <CLI/CLI.hpp>

#include <utility>

namespace workcell::cli {

ExitStatus run_exit_status(const sim::Summary& summary) {
  constexpr std::pair<std::string_view, ExitStatus> kStatuses[] = {
      {"ok", ExitStatus::ok},           {"degraded", ExitStatus::degraded}, {"failed", ExitStatus::failed},
      {"refused", ExitStatus::refused}, {"aborted", ExitStatus::aborted},   {"timeout", ExitStatus::timeout},
      {"fault", ExitStatus::fault}};
  for (const auto& [status, exit] : kStatuses)
    if (summary.status == status) return exit;
  return ExitStatus::error;
}

void exit_with(ExitStatus status) {
  if (status != ExitStatus::ok) throw CLI::RuntimeError(code(status));
}

}  // namespace workcell::cli
