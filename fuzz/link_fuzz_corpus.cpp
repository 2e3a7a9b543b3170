// Writes the link fuzzer's seed corpus: one packet file per sample message of the link's tests
// (tests/link/support.hpp), which tests/link/corpus_test.cpp compares with the committed files.
// Usage: link_fuzz_corpus DIRECTORY
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "support.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: link_fuzz_corpus DIRECTORY\n");
    return 2;
  }
  const std::filesystem::path directory = argv[1];
  std::filesystem::create_directories(directory);
  const auto messages = workcell::link::test::every_message();
  for (std::size_t i = 0; i < messages.size(); ++i) {
    const auto bytes = workcell::link::test::encoded(messages[i]);
    std::ofstream(directory / workcell::link::test::corpus_file_name(i, messages[i]), std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  return 0;
}
