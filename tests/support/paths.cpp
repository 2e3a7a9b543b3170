#include "support/paths.hpp"

namespace workcell::test {

std::string source_dir() { return WORKCELL_SOURCE_DIR; }
std::string workcell_cli() { return WORKCELL_CLI; }

}  // namespace workcell::test
