#include "fzm/process/binaries.hpp"

#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace fzm::process {

namespace fs = std::filesystem;

std::string override_variable(std::string_view binary) {
  std::string_view name = binary;
  if (name.substr(0, 4) == "fzm-") name.remove_prefix(4);
  std::string var = "FZM_";
  if (name != "fzm") {
    for (char c : name)
      var += c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    var += '_';
  }
  return var + "BIN";
}

std::optional<std::vector<std::string>> binary_override(std::string_view binary) {
  const char* value = std::getenv(override_variable(binary).c_str());
  if (value == nullptr || *value == '\0') return std::nullopt;
  std::istringstream in(value);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  if (words.empty()) return std::nullopt;
  return words;
}

std::string self_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

bool is_executable(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec) && ::access(path.c_str(), X_OK) == 0;
}

std::optional<std::string> find_executable(std::string_view command, const std::vector<std::string>& dirs) {
  std::vector<std::string> search = dirs;
  if (const char* path = std::getenv("PATH")) {
    std::stringstream in(path);
    for (std::string dir; std::getline(in, dir, ':');) search.push_back(dir.empty() ? "." : dir);
  }
  for (const auto& dir : search) {
    if (dir.empty()) continue;
    const std::string candidate = (fs::path(dir) / command).string();
    if (is_executable(candidate)) return candidate;
  }
  return std::nullopt;
}

std::vector<std::string> command_for(std::string_view binary, const std::vector<std::string>& dirs) {
  if (auto over = binary_override(binary)) return *over;
  for (const auto& dir : dirs) {
    if (dir.empty()) continue;
    const std::string candidate = (fs::path(dir) / binary).string();
    if (is_executable(candidate)) return {candidate};
  }
  return {std::string(binary)};
}

}  // namespace fzm::process
