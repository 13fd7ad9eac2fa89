// fzm-arm as a process, over DDS, against its contract (docs/arm.md,
// "Contract"): each clause of the conformance kit (common/conform, the same
// clauses `fzm conform arm` runs) is one test. Runs against a replacement
// too: FZM_ARM_BIN="my-arm-controller --flag".
#include "fzm/testing/conform.hpp"

namespace fzm::arm {
namespace {

class ArmContract : public fzm::testing::ClauseTest {};

TEST_P(ArmContract, Holds) {
  expect_clause_holds("arm", "fzm-arm");
}

INSTANTIATE_TEST_SUITE_P(Clauses, ArmContract, ::testing::ValuesIn(fzm::testing::clause_ids("arm")),
                         fzm::testing::clause_test_name);

}  // namespace
}  // namespace fzm::arm
