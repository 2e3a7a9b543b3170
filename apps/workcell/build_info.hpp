#pragma once
// What built this binary, for --version and run.json. Defined in a source generated at build time
// (cmake/BuildInfo.cmake), the only object a new commit recompiles.
#include <string_view>

namespace workcell::cli {

// CMake's project version, e.g. "0.1.0".
std::string_view program_version();
// The git commit of the source tree, with "-dirty" when tracked files had changed; "unknown" when
// it was not a git checkout.
std::string_view program_commit();

}  // namespace workcell::cli
