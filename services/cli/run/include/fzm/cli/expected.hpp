#pragma once
// A scenario's expected result: the sibling file `<stem>.expected.json` of
// `<stem>.yaml` (scenarios/office/exp3.yaml -> scenarios/office/
// exp3.expected.json) records how a run of it ends: its end reason, step
// count and state hash. `fzm run SCENARIO --check-expected` compares every
// run against it; `fzm run SCENARIO --write-expected` writes it. Since
// lockstep runs are bit-identical, the hash is a fact of the code: a
// change that moves anything moves it, and the file is refreshed with the
// commit that intends the change (docs/cli.md, "Expected files").
//
// Reading, writing and comparing, without DDS.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace fzm::cli {

// The `format` field: a reader refuses any other (a later format bumps the number).
inline constexpr const char* kExpectedFormat = "fzm-run-expected/1";

struct Expected {
  std::string scenario;  // the scenario's name (informative)
  std::string end_reason;
  std::uint64_t steps = 0;
  std::string state_hash;  // 16 hex digits
  int runs = 1;            // how many runs, all with this hash, it was written from
  std::string refresh;     // the command that rewrites it
};

// A file that is not an expected file of this format; what() names the file.
class ExpectedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `<dir>/<stem>.expected.json` beside `scenario`.
std::filesystem::path expected_file_for(const std::filesystem::path& scenario);

// How the scenario is named in messages and in the refresh command: from
// the last "scenarios" folder on (scenarios/office/exp3.yaml) when the path
// has one, so the file's content does not depend on where it was written
// from; else the path as given.
std::string scenario_display_path(const std::filesystem::path& scenario);

// "fzm run scenarios/office/exp3.yaml --repeat 5 --write-expected" (no
// --repeat for 1).
std::string refresh_command(const std::string& scenario_display, int runs);

// Pretty JSON, one field a line, in a fixed order, ending in a newline.
std::string expected_to_json(const Expected& expected);
// Throws ExpectedError naming `file` when `text` is not JSON, lacks a
// field, has an unknown one or another format.
Expected expected_from_json(const std::string& text, const std::string& file);
// Reads `file`; a missing file is an ExpectedError too.
Expected read_expected_file(const std::filesystem::path& file);
// Writes `file` whole (through a temporary beside it, then renamed).
void write_expected_file(const std::filesystem::path& file, const Expected& expected);

// One field that differs: its name ("state_hash"), the recorded value and the observed one.
struct Difference {
  std::string field;
  std::string recorded;
  std::string observed;
};

// The fields of `expected` a run with this end, step count and hash
// differs in, in the order end_reason, steps, state_hash.
std::vector<Difference> compare(const Expected& expected, const std::string& end_reason, std::uint64_t steps,
                                const std::string& state_hash);

// The how-to that ends every expected-file message:
// "If this change is intended, refresh it with:\n  <refresh>\n".
std::string refresh_advice(const std::string& refresh);
// "<file>: run 2 of 5 differs from the recorded result:" then a line per
// difference ("  state_hash  recorded 0123…  observed 4567…") and the advice.
std::string mismatch_message(const std::string& file, int run, int runs,
                             const std::vector<Difference>& differences, const std::string& refresh);
// An ExpectedError's what() (it names the file) and how to write the file.
std::string unreadable_message(const std::string& error, const std::string& refresh);

}  // namespace fzm::cli
