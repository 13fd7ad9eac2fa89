#pragma once
// The conformance kit: a role's contract as a list of clauses, each checked
// against a program over DDS, with the project's own test double on the other
// side. `fzm conform ROLE -- COMMAND...` prints the verdicts as a table; the
// project's tests run the same clauses against its own binaries, so the kit
// and the tests cannot drift apart (docs/conformance.md).
//
//   const auto report = fzm::conform::run_clauses(fzm::conform::navigator_clauses(), target);
//   fzm::conform::print_table(std::cout, report);
//   return report.passed() ? 0 : 1;

#include <chrono>
#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fzm/dds/endpoint_graph.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/process/child.hpp"

namespace fzm::conform {

// The program under test: its argv (a clause appends the contract's options
// it exercises, such as --robot or --exit-on-clock-end), added environment
// and working directory, and where its output goes.
struct Target {
  std::vector<std::string> command;
  std::map<std::string, std::string> env;
  std::string working_dir;
  // Where its output goes: with `log_dir` set, each clause's run to
  // <log_dir>/<clause id>.log; otherwise as `output` says.
  std::string log_dir;
  process::Output output = process::Output::kDiscard;
};

// What one clause found: each failed expectation, and what was seen.
class Check {
 public:
  // A failed expectation is recorded and the clause goes on.
  bool expect(bool ok, const std::string& what);
  // A failed requirement is recorded and ends the clause (throws Abort).
  void require(bool ok, const std::string& what);
  // What was seen, for the table's evidence column (also when it passed).
  void note(const std::string& evidence);

  bool passed() const { return failures_.empty(); }
  const std::vector<std::string>& failures() const { return failures_; }
  const std::vector<std::string>& notes() const { return notes_; }

  struct Abort {};  // thrown by require(); caught by run_clauses

 private:
  std::vector<std::string> failures_;
  std::vector<std::string> notes_;
};

// A running clause: its own DDS domain (leased), the target started on it.
class ClauseRun {
 public:
  // Starts an observer on the domain first, so that it discovers every
  // endpoint the double and the target create.
  ClauseRun(const Target& target, std::string clause_id, int domain_id, Check& check);
  ~ClauseRun();
  int domain() const { return domain_; }
  Check& check() { return check_; }
  // Starts the target with `extra_args` appended; FZM_DOMAIN set to this
  // clause's domain. Throws std::system_error if it cannot be started.
  process::Child& start(const std::vector<std::string>& extra_args = {});
  process::Child& child();
  // What every clause begins with: starts the target with `extra_args`,
  // then waits until `matched(poll)` -- the double's own check that the
  // target matched every topic it plays -- holds: up to `timeout`, less once
  // the discovery data has shown for 3 s an endpoint that cannot match.
  // Unmatched, it requires (ends the clause) with the evidence: `report()`
  // (the double's view of its endpoints), the endpoints that cannot
  // connect and why, the target's state. Matched, it waits `settle` more:
  // a reader on another DDS implementation may learn a Fast DDS writer a
  // second after the writer reported the match (docs/conformance.md).
  void start_and_match(const std::vector<std::string>& extra_args,
                       const std::function<bool(std::chrono::milliseconds poll)>& matched,
                       const std::function<std::string()>& report,
                       std::chrono::milliseconds timeout = std::chrono::seconds(30),
                       std::chrono::milliseconds settle = std::chrono::seconds(1));
  // The target's exit status if it has ended, for evidence.
  std::string describe_child();
  // The target's end within `timeout` of `cause`: still running is a failed
  // requirement (it ends the clause); its status is noted as evidence.
  process::ExitStatus require_end(std::chrono::milliseconds timeout, const std::string& cause);
  // ... and, expected, that it ended with exit status `code`.
  void require_exit(std::chrono::milliseconds timeout, const std::string& cause, int code = 0);
  // The endpoints on the domain that cannot connect to a peer on their
  // topic, and why (fzm/dds/endpoint_graph.hpp), "" when none: the
  // evidence for a target that never matched. Call it while the double
  // still exists.
  std::string connection_problems() const;

 private:
  const Target& target_;
  std::string clause_id_;
  int domain_;
  Check& check_;
  std::unique_ptr<process::Child> child_;
  std::unique_ptr<dds::EndpointGraph> graph_;
  std::unique_ptr<dds::Participant> observer_;
};

// Polls `condition` every 10 ms for up to `timeout`; true once it holds.
bool eventually(const std::function<bool()>& condition, std::chrono::milliseconds timeout);

struct Clause {
  std::string id;        // "steps.answered-once": what a user filters on
  std::string contract;  // the sentence of the contract it checks
  std::function<void(ClauseRun&)> run;
};

struct Verdict {
  std::string id;
  std::string contract;
  bool passed = false;
  std::vector<std::string> failures;
  std::vector<std::string> evidence;
  std::chrono::milliseconds took{0};
};

struct Report {
  std::string role;
  std::vector<Verdict> verdicts;
  bool passed() const;
};

// Runs each clause (those whose id starts with one of `only`, if given) on a
// fresh leased domain with a fresh instance of the target, one after the
// other; `progress` (if set) is told each verdict as it comes.
Report run_clauses(const std::string& role, const std::vector<Clause>& clauses, const Target& target,
                   const std::vector<std::string>& only = {},
                   const std::function<void(const Verdict&)>& progress = {});

// The report as a table: clause, pass/FAIL, the contract's sentence, the
// evidence (every failure; the notes); a last line with the totals.
void print_table(std::ostream& out, const Report& report, bool markdown = false);

}  // namespace fzm::conform
