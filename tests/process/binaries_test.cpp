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

}  // namespace
}  // namespace fzm::process
