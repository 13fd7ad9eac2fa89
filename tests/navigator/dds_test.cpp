// fzm-navigator as a process, over DDS, against its contract
// (docs/navigator.md, "Contract"): each clause of the conformance kit
// (common/conform, the same clauses `fzm conform navigator` runs) is one
// test. Runs against a replacement too: FZM_NAVIGATOR_BIN="my-navigator --flag".
#include "fzm/testing/conform.hpp"

namespace fzm::navigator {
namespace {

class NavigatorContract : public fzm::testing::ClauseTest {};

TEST_P(NavigatorContract, Holds) {
  expect_clause_holds("navigator", "fzm-navigator");
}

INSTANTIATE_TEST_SUITE_P(Clauses, NavigatorContract,
                         ::testing::ValuesIn(fzm::testing::clause_ids("navigator")),
                         fzm::testing::clause_test_name);

}  // namespace
}  // namespace fzm::navigator
