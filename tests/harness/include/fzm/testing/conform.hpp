#pragma once
// A role's conformance clauses as gtest cases, one test per clause, run
// against the project's own program (or FZM_<NAME>_BIN's replacement):
//
//   class ArmContract : public fzm::testing::ClauseTest {};
//   TEST_P(ArmContract, Holds) { expect_clause_holds("arm", "fzm-arm"); }
//   INSTANTIATE_TEST_SUITE_P(Clauses, ArmContract,
//       ::testing::ValuesIn(fzm::testing::clause_ids("arm")), fzm::testing::clause_test_name);
//
// Header-only: the test links fzm_conform and fzm_test_harness.
#include <gtest/gtest.h>

#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fzm/conform/roles.hpp"
#include "fzm/testing/harness.hpp"

namespace fzm::testing {

inline const conform::Role& conform_role(const std::string& name) {
  const auto* role = conform::role_named(name);
  if (role == nullptr) throw std::invalid_argument("no conformance role " + name);
  return *role;
}

inline std::vector<std::string> clause_ids(const std::string& role) {
  std::vector<std::string> ids;
  for (const auto& c : conform_role(role).clauses()) ids.push_back(c.id);
  return ids;
}

// "steps.answered-once" -> "steps_answered_once": a gtest name.
inline std::string clause_test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  for (char& ch : name)
    if (ch == '.' || ch == '-') ch = '_';
  return name;
}

class ClauseTest : public ::testing::TestWithParam<std::string> {
 protected:
  // Runs the clause GetParam() of `role` against `program` (a project
  // program, swapped by FZM_<NAME>_BIN as everywhere) with `args` after it.
  void expect_clause_holds(const std::string& role, const std::string& program,
                           const std::vector<std::string>& args = {}) {
    conform::Target target;
    target.command = command_for(program, args);
    target.output = process::Output::kInherit;
    std::vector<conform::Clause> one;
    for (auto& c : conform_role(role).clauses())
      if (c.id == GetParam()) one.push_back(std::move(c));
    ASSERT_EQ(one.size(), 1u);
    const auto report = conform::run_clauses(role, one, target);
    ASSERT_EQ(report.verdicts.size(), 1u);
    const auto& v = report.verdicts.front();
    std::cout << "[clause] " << v.id << ": " << v.contract << "\n";
    for (const auto& n : v.evidence) std::cout << "[seen] " << n << "\n";
    for (const auto& f : v.failures) ADD_FAILURE() << f;
    EXPECT_TRUE(v.passed);
  }
};

}  // namespace fzm::testing
