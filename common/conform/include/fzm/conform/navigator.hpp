#pragma once
// The navigator's contract (docs/navigator.md, "Contract"), clause by clause,
// for `fzm conform navigator -- COMMAND...` and tests/navigator/dds_test.cpp.
// The kit plays the simulator (fake_sim.hpp): legacy clauses send each
// sample once and without the lockstep protocol, as a plain driver does;
// `lockstep.*` clauses speak the protocol as fzm-sim does. Checks are on
// signs, states and the protocol, never on one implementation's numbers.

#include <vector>

#include "fzm/conform/clause.hpp"

namespace fzm::conform {

std::vector<Clause> navigator_clauses();

}  // namespace fzm::conform
