#pragma once
// The project's contracts as the logger's core sees them: the embedded IDL
// text of idl/*.idl (fzm::msg::idl_sources(), no DDS), parsed once.

#include <string>
#include <vector>

#include "fzm/logger/idl.hpp"

namespace fzm::logger {

// Every idl/*.idl file, in dependency order.
const std::vector<IdlFile>& contract_files();
// All of them parsed into one registry (parsed on first use; throws IdlError
// if the contracts do not parse, which a unit test rules out).
const TypeRegistry& contract_registry();

}  // namespace fzm::logger
