#pragma once
// libFuzzer's initialiser for the fuzzers of readers whose inputs name robot files or the parts
// library: they are read from this source tree. Included by one file of each fuzzer, which it
// gives its LLVMFuzzerInitialize.
#include "workcell/config/data_directory.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  workcell::config::set_data_directory_option(WORKCELL_SOURCE_DIR);
  return 0;
}
