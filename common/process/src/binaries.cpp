#include "fzm/process/binaries.hpp"

#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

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

std::vector<std::string> split_command_line(std::string_view line) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == ' ' || c == '\t' || c == '\n') {
      if (in_word) words.push_back(std::move(word));
      word.clear();
      in_word = false;
      continue;
    }
    in_word = true;
    if (c == '\\') {
      if (++i == line.size()) throw std::invalid_argument("a trailing backslash");
      word += line[i];
    } else if (c == '\'') {
      const auto end = line.find('\'', i + 1);
      if (end == std::string_view::npos) throw std::invalid_argument("an unterminated ' quote");
      word += line.substr(i + 1, end - i - 1);
      i = end;
    } else if (c == '"') {
      for (++i;; ++i) {
        if (i >= line.size()) throw std::invalid_argument("an unterminated \" quote");
        if (line[i] == '"') break;
        if (line[i] == '\\' && i + 1 < line.size() &&
            std::string_view("\"\\$`").find(line[i + 1]) != std::string_view::npos)
          ++i;
        word += line[i];
      }
    } else {
      word += c;
    }
  }
  if (in_word) words.push_back(std::move(word));
  return words;
}

std::vector<std::string> override_command_line(std::string_view variable, std::string_view value) {
  std::vector<std::string> words;
  try {
    words = split_command_line(value);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("$" + std::string(variable) + ": " + e.what() + " in '" + std::string(value) +
                                "'");
  }
  if (!words.empty() && words.front().find('/') != std::string::npos &&
      fs::path(words.front()).is_relative()) {
    std::error_code ec;
    const fs::path cwd = fs::current_path(ec);
    if (!ec) words.front() = (cwd / words.front()).lexically_normal().string();
  }
  return words;
}

std::optional<std::vector<std::string>> binary_override(std::string_view binary) {
  const std::string variable = override_variable(binary);
  const char* value = std::getenv(variable.c_str());
  if (value == nullptr) return std::nullopt;
  auto words = override_command_line(variable, value);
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
