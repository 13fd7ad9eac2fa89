#pragma once
// Where the project's programs are found, and the one rule that replaces one
// of them: $FZM_<NAME>_BIN. `fzm run`, the launcher and the test harness all
// resolve programs here, so a replacement component (another navigator, a
// real robot's driver) is swapped in the same way everywhere.
//
//   override_variable("fzm-navigator")  == "FZM_NAVIGATOR_BIN"
//   override_variable("fzm-test-peer")  == "FZM_TEST_PEER_BIN"
//   override_variable("fzm")            == "FZM_BIN"
//   command_for("fzm-sim", {self_dir()}) -> $FZM_SIM_BIN split as a shell would if set,
//                                           else <self_dir>/fzm-sim if executable,
//                                           else "fzm-sim" (left to $PATH at exec)

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fzm::process {

// The environment variable that overrides program `binary` ("fzm-" prefix
// dropped, '-' -> '_', upper case, "_BIN" appended; "fzm" -> "FZM_BIN").
std::string override_variable(std::string_view binary);

// Splits `line` into words as a POSIX shell does, without any expansion:
// blanks separate words; '...' is literal; "..." is literal except that a
// backslash before " \ $ or ` keeps that character; a backslash outside
// quotes keeps the next character. So `"/opt/my nav/bin" --speed 0.4` is
// three words. Throws
// std::invalid_argument on an unterminated quote or a trailing backslash.
std::vector<std::string> split_command_line(std::string_view line);

// The override's command line ($VAR split by split_command_line), if the
// variable is set and not blank. A relative program path ("build/bin/x",
// "./x") is made absolute against the current directory, so it names the
// same file when the process is started elsewhere (`fzm run` starts them in
// the scenario's folder). Throws std::invalid_argument, naming the
// variable, on a malformed value.
std::optional<std::vector<std::string>> binary_override(std::string_view binary);
// The same rule for a value already read (the launcher reads the environment
// through its own hook): `variable` only names it in errors; empty when
// `value` is blank.
std::vector<std::string> override_command_line(std::string_view variable, std::string_view value);

// The directory of the running executable ("" if /proc/self/exe is unreadable).
// Installed, every fzm program sits beside `fzm`.
std::string self_dir();

// Whether `path` names a regular file this process may execute.
bool is_executable(const std::string& path);

// `command` (no '/') in the first of `dirs`, then of $PATH, where it is an
// executable file; nullopt when none has it.
std::optional<std::string> find_executable(std::string_view command, const std::vector<std::string>& dirs);

// The command line that runs project program `binary`: its override if set,
// else `binary` in the first of `dirs` that holds it as an executable, else
// `binary` alone (execvp then looks it up on $PATH).
std::vector<std::string> command_for(std::string_view binary, const std::vector<std::string>& dirs);

}  // namespace fzm::process
