#include "run_record.hpp"

#include <fmt/chrono.h>
#include <fmt/core.h>
#include <openssl/evp.h>

#include <array>
#include <chrono>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "build_info.hpp"

namespace workcell::cli {

namespace fs = std::filesystem;

namespace {

// One per process: what main was given.
struct Invocation {
  std::vector<std::string> args;
  std::string working_directory;
  std::string start_time;
};
Invocation& invocation() {
  static Invocation i;
  return i;
}

std::string sha256_hex(std::string_view bytes) {
  const std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int size = 0;
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1 ||
      EVP_DigestUpdate(ctx.get(), bytes.data(), bytes.size()) != 1 ||
      EVP_DigestFinal_ex(ctx.get(), digest.data(), &size) != 1)
    throw std::runtime_error("SHA-256 failed (libcrypto)");
  std::string hex;
  for (unsigned int i = 0; i < size; ++i) hex += fmt::format("{:02x}", digest[i]);
  return hex;
}

std::string file_sha256(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), {}};
  if (!in.eof() && !in) throw std::runtime_error("cannot read " + file.string() + " for its SHA-256");
  return sha256_hex(bytes);
}

// "KEY=VALUE" as config::Document::set splits it.
std::pair<std::string, std::string> split_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  return {assignment.substr(0, eq), eq == std::string::npos ? "" : assignment.substr(eq + 1)};
}

}  // namespace

void record_invocation(int argc, const char* const* argv) {
  auto& i = invocation();
  i.args.assign(argv, argv + argc);
  std::error_code ec;
  i.working_directory = fs::current_path(ec).string();
  // fmt 9 formats a time_point in local time: the std::tm of UTC is formatted instead.
  i.start_time = fmt::format("{:%Y-%m-%dT%H:%M:%SZ}",
                             fmt::gmtime(std::chrono::system_clock::to_time_t(std::chrono::system_clock::now())));
}

std::string run_json(const RunRecord& record, ExitStatus status) {
  const auto& i = invocation();
  nlohmann::ordered_json j;
  j["format"] = "workcell-run-1";
  j["program"] = {{"version", program_version()}, {"commit", program_commit()}};
  j["command_line"] = i.args;
  j["working_directory"] = i.working_directory;
  const auto hashed = [](const fs::path& file) {
    return nlohmann::ordered_json{{"path", file.string()}, {"sha256", file_sha256(file)}};
  };
  j["scenario"] = record.scenario.empty() ? nlohmann::ordered_json(nullptr) : hashed(record.scenario);
  auto inputs = nlohmann::ordered_json::array();
  for (const auto& file : record.inputs) inputs.push_back(hashed(file));
  j["inputs"] = inputs;
  // In the order given; a key given twice holds its last value, the one in effect.
  auto overrides = nlohmann::ordered_json::object();
  for (const auto& o : record.overrides) {
    const auto [key, value] = split_override(o);
    overrides[key] = value;
  }
  j["overrides"] = overrides;
  j["start_time_utc"] = i.start_time;
  j["exit_status"] = code(status);
  return j.dump(2) + "\n";
}

fs::path default_output_directory(const fs::path& directory, const std::vector<std::string>& overrides) {
  // The overrides in effect: a later --set of a key replaces an earlier one, as in the scenario.
  std::map<std::string, std::string> by_key;
  for (const auto& o : overrides) {
    auto [key, value] = split_override(o);
    by_key[key] = std::move(value);
  }
  if (by_key.empty() || by_key.contains("output.directory")) return directory;
  std::string text;
  for (const auto& [key, value] : by_key) text += key + "=" + value + "\n";
  auto name = directory.lexically_normal();
  if (name.filename().empty()) name = name.parent_path();
  return name.parent_path() / (name.filename().string() + "+" + sha256_hex(text).substr(0, 8));
}

}  // namespace workcell::cli
