#pragma once
// Options several sub-commands share, defined once so that they behave alike.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace workcell::cli {

// --set KEY=VALUE, repeatable; each takes exactly one value, so `--set k=v SCENARIO` leaves the
// scenario to its positional.
CLI::Option* add_overrides_option(CLI::App* cmd, std::vector<std::string>& overrides);

}  // namespace workcell::cli
