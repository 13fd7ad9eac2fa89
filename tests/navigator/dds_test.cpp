// fzm-navigator as a process, over DDS, against its contract
// (docs/navigator.md, "Contract"): each clause of the conformance kit
// (common/conform, the same clauses `fzm conform navigator` runs) is one
// test. Runs against a replacement too: FZM_NAVIGATOR_BIN="my-navigator --flag".
#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "fzm/conform/navigator.hpp"
#include "fzm/testing/harness.hpp"

namespace fzm::navigator {
namespace {

std::vector<std::string> clause_ids() {
  std::vector<std::string> ids;
  for (const auto& c : conform::navigator_clauses()) ids.push_back(c.id);
  return ids;
}

class NavigatorContract : public ::testing::TestWithParam<std::string> {};

TEST_P(NavigatorContract, Holds) {
  conform::Target target;
  target.command = fzm::testing::command_for("fzm-navigator");
  target.output = process::Output::kInherit;
  std::vector<conform::Clause> one;
  for (auto& c : conform::navigator_clauses())
    if (c.id == GetParam()) one.push_back(std::move(c));
  ASSERT_EQ(one.size(), 1u);
  const auto report = conform::run_clauses("navigator", one, target);
  ASSERT_EQ(report.verdicts.size(), 1u);
  const auto& v = report.verdicts.front();
  std::cout << "[clause] " << v.id << ": " << v.contract << "\n";
  for (const auto& n : v.evidence) std::cout << "[seen] " << n << "\n";
  for (const auto& f : v.failures) ADD_FAILURE() << f;
  EXPECT_TRUE(v.passed);
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  for (char& ch : name)
    if (ch == '.' || ch == '-') ch = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Clauses, NavigatorContract, ::testing::ValuesIn(clause_ids()), test_name);

}  // namespace
}  // namespace fzm::navigator
