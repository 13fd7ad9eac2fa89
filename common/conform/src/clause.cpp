#include "fzm/conform/clause.hpp"

#include <optional>
#include <ostream>
#include <sstream>
#include <system_error>
#include <thread>

#include "fzm/dds/domain_lease.hpp"

namespace fzm::conform {

bool Check::expect(bool ok, const std::string& what) {
  if (!ok) failures_.push_back(what);
  return ok;
}

void Check::require(bool ok, const std::string& what) {
  if (!ok) {
    failures_.push_back(what);
    throw Abort{};
  }
}

void Check::note(const std::string& evidence) {
  notes_.push_back(evidence);
}

ClauseRun::ClauseRun(const Target& target, std::string clause_id, int domain_id, Check& check)
    : target_(target),
      clause_id_(std::move(clause_id)),
      domain_(domain_id),
      check_(check),
      graph_(std::make_unique<dds::EndpointGraph>()),
      observer_(std::make_unique<dds::Participant>(dds::ParticipantOptions{
          .domain_id = domain_id, .name = "fzm-conform-observer", .discovery = graph_.get()})) {}

// The target first (it is stopped: SIGTERM, then SIGKILL), then the observer.
ClauseRun::~ClauseRun() {
  child_.reset();
  observer_.reset();
}

std::string ClauseRun::connection_problems() const {
  std::ostringstream out;
  dds::print_endpoints(out, graph_->snapshot(), true);
  return out.str();
}

process::Child& ClauseRun::start(const std::vector<std::string>& extra_args) {
  process::Spec spec;
  spec.argv = target_.command;
  spec.argv.insert(spec.argv.end(), extra_args.begin(), extra_args.end());
  spec.env = target_.env;
  spec.env["FZM_DOMAIN"] = std::to_string(domain_);
  spec.working_dir = target_.working_dir;
  spec.output = target_.output;
  if (!target_.log_dir.empty()) {
    spec.output = process::Output::kFile;
    spec.output_file = target_.log_dir + "/" + clause_id_ + ".log";
    check_.note("the target's output: " + spec.output_file);
  }
  child_ = std::make_unique<process::Child>(process::Child::spawn(spec));
  return *child_;
}

void ClauseRun::start_and_match(const std::vector<std::string>& extra_args,
                                const std::function<bool(std::chrono::milliseconds)>& matched,
                                const std::function<std::string()>& report, std::chrono::milliseconds timeout,
                                std::chrono::milliseconds settle) {
  using Clock = std::chrono::steady_clock;
  constexpr auto kBrokenFor = std::chrono::seconds(3);
  start(extra_args);
  const auto until = Clock::now() + timeout;
  std::optional<Clock::time_point> broken_since;
  bool ok = false;
  while (!(ok = matched(std::chrono::milliseconds(200))) && Clock::now() < until) {
    const auto now = Clock::now();
    if (connection_problems().empty()) {
      broken_since.reset();
    } else if (!broken_since) {
      broken_since = now;
    } else if (now - *broken_since >= kBrokenFor) {
      break;
    }
  }
  if (!ok) {
    if (report) check_.note(report());
    if (const auto why = connection_problems(); !why.empty()) check_.note("cannot connect:\n" + why);
    check_.note(describe_child());
    check_.require(false, broken_since
                              ? std::string("the contract's topics were not all matched: some cannot match")
                              : "the contract's topics were not all matched within " +
                                    std::to_string(timeout.count() / 1000) + " s");
  }
  std::this_thread::sleep_for(settle);
}

process::Child& ClauseRun::child() {
  if (!child_) throw std::logic_error("conform: the clause started no target");
  return *child_;
}

std::string ClauseRun::describe_child() {
  if (!child_) return "not started";
  const auto status = child_->poll();
  return status ? "the target ended: " + status->describe() : "the target is running";
}

process::ExitStatus ClauseRun::require_end(std::chrono::milliseconds timeout, const std::string& cause) {
  const auto status = child().wait_for(timeout);
  check_.require(status.has_value(),
                 "still running " + std::to_string(timeout.count() / 1000) + " s after " + cause);
  check_.note("the target ended: " + status->describe());
  return *status;
}

void ClauseRun::require_exit(std::chrono::milliseconds timeout, const std::string& cause, int code) {
  const auto status = require_end(timeout, cause);
  check_.expect(
      !status.signaled && status.code == code,
      "after " + cause + ": " + status.describe() + " (expected exit status " + std::to_string(code) + ")");
}

bool eventually(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

bool Report::passed() const {
  for (const auto& v : verdicts)
    if (!v.passed) return false;
  return !verdicts.empty();
}

Report run_clauses(const std::string& role, const std::vector<Clause>& clauses, const Target& target,
                   const std::vector<std::string>& only,
                   const std::function<void(const Verdict&)>& progress) {
  Report report{role, {}};
  for (const auto& clause : clauses) {
    if (!only.empty()) {
      bool wanted = false;
      for (const auto& prefix : only) wanted = wanted || clause.id.rfind(prefix, 0) == 0;
      if (!wanted) continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    Check check;
    {
      dds::DomainLease domain;
      ClauseRun run(target, clause.id, domain.id(), check);
      try {
        clause.run(run);
      } catch (const Check::Abort&) {
        // require() recorded why.
      } catch (const std::system_error& e) {
        check.expect(false, std::string("cannot start the target: ") + e.what());
      } catch (const std::exception& e) {
        check.expect(false, std::string("the clause failed: ") + e.what());
      }
      // The run (and the target with it: SIGTERM, then SIGKILL) ends here,
      // before the next clause's target starts.
    }
    Verdict v{clause.id,
              clause.contract,
              check.passed(),
              check.failures(),
              check.notes(),
              std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0)};
    if (progress) progress(v);
    report.verdicts.push_back(std::move(v));
  }
  return report;
}

namespace {
// A multi-line text under the table's column: continuation lines indented
// to it, no trailing newline.
std::string indented(std::string text) {
  while (!text.empty() && text.back() == '\n') text.pop_back();
  std::string out;
  for (const char c : text) {
    out += c;
    if (c == '\n') out += "                ";
  }
  return out;
}
}  // namespace

void print_table(std::ostream& out, const Report& report, bool markdown) {
  std::size_t passed = 0;
  if (markdown) {
    out << "| clause | verdict | contract | evidence |\n|---|---|---|---|\n";
  }
  for (const auto& v : report.verdicts) {
    passed += v.passed ? 1 : 0;
    std::string evidence;
    for (const auto& f : v.failures) evidence += (evidence.empty() ? "" : "; ") + f;
    for (const auto& n : v.evidence) evidence += (evidence.empty() ? "" : "; ") + n;
    if (markdown) {
      std::string cell;  // one table row: line breaks as <br>
      for (const char c : indented(evidence)) cell += c == '\n' ? std::string("<br>") : std::string(1, c);
      evidence = cell;
      out << "| `" << v.id << "` | " << (v.passed ? "pass" : "**FAIL**") << " | " << v.contract << " | "
          << evidence << " |\n";
    } else {
      out << (v.passed ? "pass  " : "FAIL  ") << v.id << " (" << v.took.count() << " ms)\n"
          << "      contract: " << v.contract << "\n";
      for (const auto& f : v.failures) out << "      failed:   " << indented(f) << "\n";
      for (const auto& n : v.evidence) out << "      seen:     " << indented(n) << "\n";
    }
  }
  out << (markdown ? "\n" : "") << report.role << ": " << passed << " of " << report.verdicts.size()
      << " clauses pass\n";
}

}  // namespace fzm::conform
