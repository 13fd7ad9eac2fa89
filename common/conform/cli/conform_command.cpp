#include "conform_command.hpp"

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "fzm/conform/roles.hpp"
#include "fzm/process/binaries.hpp"

namespace fzm::conform {
namespace {

struct ConformOptions {
  std::string role;
  std::vector<std::string> command;
  std::vector<std::string> only;
  std::string log_dir;
  bool markdown = false;
  bool list = false;
};

int conform(const ConformOptions& o) {
  const Role* role = role_named(o.role);
  if (role == nullptr) {
    std::cerr << "fzm conform: no role '" << o.role << "' (fzm conform --help lists them)\n";
    return 2;
  }
  const auto clauses = role->clauses();
  if (clauses.empty()) {
    // Refused rather than passed: a role with no clauses proves nothing.
    std::cerr << "fzm conform: the kit has no clauses for the " << o.role << " role yet (" << role->contract
              << "; docs/conformance.md)\n";
    return 2;
  }
  if (o.list) {
    for (const auto& c : clauses) std::cout << c.id << "\n    " << c.contract << "\n";
    return 0;
  }
  if (o.command.empty()) {
    std::cerr << "fzm conform: no program to test: fzm conform " << o.role << " -- COMMAND [ARGS...]\n";
    return 2;
  }
  Target target;
  target.command = o.command;
  target.log_dir = o.log_dir.empty() ? (std::filesystem::temp_directory_path() /
                                        ("fzm-conform-" + o.role + "-" + std::to_string(::getpid())))
                                           .string()
                                     : o.log_dir;
  std::filesystem::create_directories(target.log_dir);
  std::size_t selected = 0;
  for (const auto& c : clauses) {
    bool wanted = o.only.empty();
    for (const auto& prefix : o.only) wanted = wanted || c.id.rfind(prefix, 0) == 0;
    selected += wanted ? 1 : 0;
  }
  std::cerr << "fzm conform " << o.role << ": " << selected << " of " << clauses.size()
            << " clauses against '" << o.command.front() << "'; its output in " << target.log_dir << "/\n";
  const Report report = run_clauses(o.role, clauses, target, o.only, [](const Verdict& v) {
    std::cerr << "  " << (v.passed ? "pass " : "FAIL ") << v.id << " (" << v.took.count() << " ms)\n";
  });
  if (report.verdicts.empty()) {
    std::cerr << "fzm conform: no clause matches --only\n";
    return 2;
  }
  print_table(std::cout, report, o.markdown);
  return report.passed() ? 0 : 1;
}

}  // namespace

void add_conform_commands(CLI::App& root, app::CliContext& context) {
  auto options = std::make_shared<ConformOptions>();
  auto* cmd = root.add_subcommand(
      "conform",
      "Test a program against a role's contract over DDS, clause by clause (docs/conformance.md): "
      "fzm conform navigator -- ./my-navigator --its-flags");
  std::vector<std::string> names;
  std::string described;
  for (const auto& r : roles()) {
    names.push_back(r.name);
    described += (described.empty() ? "" : ", ") + r.name + " (" + r.program + ")";
  }
  cmd->add_option("role", options->role, "the role the program plays: " + described)
      ->required()
      ->check(CLI::IsMember(names));
  cmd->add_option("command", options->command, "the program and its arguments, after --");
  // One value an occurrence: a vector option would otherwise end at `--`
  // and leave the program's own options to this parser.
  cmd->add_option("--only", options->only, "run only the clauses whose id starts with this (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option(
      "--log-dir", options->log_dir,
      "where each clause's run of the program writes its output (default: a new directory in /tmp)");
  cmd->add_flag("--markdown", options->markdown, "print the table as Markdown");
  cmd->add_flag("--list", options->list, "list the role's clauses and exit");
  cmd->callback([options, &context] { context.exit_code = conform(*options); });
}

}  // namespace fzm::conform
