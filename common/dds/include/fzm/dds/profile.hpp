#pragma once
// Fast DDS XML profiles with the environment in them: a shipped profile
// (deploy/profiles/) names what differs per host -- the interface address,
// the Discovery Server's address -- as ${FZM_...} and the factory fills it
// in before handing the XML to Fast DDS, which (2.9) has no such expansion.

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace fzm::dds {

class ProfileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using Lookup = std::function<std::optional<std::string>(const std::string& name)>;

// `text` with every ${NAME} replaced by `lookup(NAME)` and every
// ${NAME:-fallback} by it or, when unset or empty, by `fallback` (itself
// expanded: ${BACKUP:-${SERVER}}). NAME is
// [A-Za-z_][A-Za-z0-9_]*. Throws ProfileError naming the variable (and the
// line) for an unset one without fallback, and for an unterminated or
// malformed ${...}. `$` not followed by `{` is kept as it is.
std::string expand_variables(std::string_view text, const Lookup& lookup);

// The process's environment as a Lookup.
Lookup environment();

}  // namespace fzm::dds
