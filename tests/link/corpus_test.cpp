#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "support.hpp"
#include "support/paths.hpp"

using namespace workcell::link;

// The fuzzer's seed corpus is the encoding of every sample message: when the format changes, this
// fails until the corpus is regenerated (scripts/fuzz --corpus).
TEST(FuzzCorpus, IsTheEncodingOfEveryMessage) {
  const std::filesystem::path directory = std::filesystem::path(workcell::test::source_dir()) / "fuzz/corpus/link";
  std::set<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) files.insert(entry.path().filename());

  std::set<std::string> expected;
  const auto messages = test::every_message();
  for (std::size_t i = 0; i < messages.size(); ++i) {
    const std::string name = test::corpus_file_name(i, messages[i]);
    expected.insert(name);
    std::ifstream in(directory / name, std::ios::binary);
    const std::vector<char> chars{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    std::vector<std::byte> bytes(chars.size());
    std::transform(chars.begin(), chars.end(), bytes.begin(), [](char c) { return static_cast<std::byte>(c); });
    EXPECT_EQ(bytes, test::encoded(messages[i])) << name << ": regenerate with scripts/fuzz --corpus";
  }
  EXPECT_EQ(files, expected) << "regenerate with scripts/fuzz --corpus";
}
