#include "options.hpp"

namespace workcell::cli {

CLI::Option* add_overrides_option(CLI::App* cmd, std::vector<std::string>& overrides) {
  return cmd->add_option("--set", overrides, "Override a scenario key (repeatable), e.g. --set conveyor.speed_mm_s=150")
      ->type_name("KEY=VALUE")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

}  // namespace workcell::cli
