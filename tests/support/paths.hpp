#pragma once
// Where the tests find the source tree (scenarios, robots, placement files) and the built
// `workcell` binary: compiled into one object only, so that a clone elsewhere rebuilds that one
// object and takes every other test object from the compiler cache.
#include <string>

namespace workcell::test {

std::string source_dir();    // absolute, without a trailing slash
std::string workcell_cli();  // absolute path of the built binary

}  // namespace workcell::test
