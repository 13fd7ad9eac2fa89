// The one rule for finding and replacing the project's programs
// (fzm/process/binaries.hpp), shared by `fzm run`, the launcher and the tests.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "fzm/process/binaries.hpp"

namespace fzm::process {
namespace {

namespace fs = std::filesystem;

TEST(Binaries, OverrideVariableNames) {
  EXPECT_EQ(override_variable("fzm-sim"), "FZM_SIM_BIN");
  EXPECT_EQ(override_variable("fzm-test-controller"), "FZM_TEST_CONTROLLER_BIN");
  EXPECT_EQ(override_variable("fzm"), "FZM_BIN");
  EXPECT_EQ(override_variable("other"), "FZM_OTHER_BIN");
}

TEST(Binaries, OverrideThenDirectoryThenPath) {
  const fs::path dir = fs::temp_directory_path() / ("fzm-binaries-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path exe = dir / "fzm-binaries-probe";
  std::ofstream(exe) << "#!/bin/sh\n";
  fs::permissions(exe, fs::perms::owner_all);
  EXPECT_EQ(command_for("fzm-binaries-probe", {"", dir.string()}), (std::vector<std::string>{exe.string()}));
  EXPECT_EQ(find_executable("fzm-binaries-probe", {dir.string()}), exe.string());
  EXPECT_EQ(find_executable("sh", {dir.string()}).value_or("").empty(), false);  // from $PATH
  EXPECT_FALSE(find_executable("fzm-binaries-none", {dir.string()}));
  EXPECT_EQ(command_for("fzm-binaries-none", {dir.string()}),
            (std::vector<std::string>{"fzm-binaries-none"}));
  ::setenv("FZM_BINARIES_PROBE_BIN", "  /opt/x/probe --flag  ", 1);
  EXPECT_EQ(command_for("fzm-binaries-probe", {dir.string()}),
            (std::vector<std::string>{"/opt/x/probe", "--flag"}));
  ::setenv("FZM_BINARIES_PROBE_BIN", "", 1);  // empty: not an override
  EXPECT_EQ(command_for("fzm-binaries-probe", {dir.string()}), (std::vector<std::string>{exe.string()}));
  ::unsetenv("FZM_BINARIES_PROBE_BIN");
  fs::remove_all(dir);
}

// What a shell would pass: a path with spaces, quoted arguments, escapes.
TEST(Binaries, OverrideIsSplitAsAShellWould) {
  EXPECT_EQ(split_command_line("  a  b\tc "), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(split_command_line("\"/opt/my nav/bin/nav\" --name 'two words' x\\ y"),
            (std::vector<std::string>{"/opt/my nav/bin/nav", "--name", "two words", "x y"}));
  EXPECT_EQ(split_command_line("\"a\\\"b\" 'c\\d' e\"f g\"h"),
            (std::vector<std::string>{"a\"b", "c\\d", "ef gh"}));
  EXPECT_EQ(split_command_line("''"), (std::vector<std::string>{""}));
  EXPECT_TRUE(split_command_line("   ").empty());
  EXPECT_THROW(split_command_line("\"open"), std::invalid_argument);
  EXPECT_THROW(split_command_line("'open"), std::invalid_argument);
  EXPECT_THROW(split_command_line("end\\"), std::invalid_argument);

  ::setenv("FZM_BINARIES_PROBE_BIN", "\"/opt/my nav/probe\" --flag 'a b'", 1);
  EXPECT_EQ(binary_override("fzm-binaries-probe"),
            (std::vector<std::string>{"/opt/my nav/probe", "--flag", "a b"}));
  // A relative path names the file from here, wherever the child starts.
  ::setenv("FZM_BINARIES_PROBE_BIN", "build/bin/x --y", 1);
  EXPECT_EQ(binary_override("fzm-binaries-probe"),
            (std::vector<std::string>{(fs::current_path() / "build/bin/x").string(), "--y"}));
  ::setenv("FZM_BINARIES_PROBE_BIN", "plain-name", 1);  // no '/': left to $PATH
  EXPECT_EQ(binary_override("fzm-binaries-probe"), (std::vector<std::string>{"plain-name"}));
  ::setenv("FZM_BINARIES_PROBE_BIN", "\"unterminated", 1);
  try {
    binary_override("fzm-binaries-probe");
    ADD_FAILURE() << "accepted an unterminated quote";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("$FZM_BINARIES_PROBE_BIN"), std::string::npos) << e.what();
  }
  ::unsetenv("FZM_BINARIES_PROBE_BIN");
}

}  // namespace
}  // namespace fzm::process
