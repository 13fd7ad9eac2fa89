#pragma once
#include <optional>
#include <string_view>

namespace fzm::dds {

// Largest domain id whose RTPS ports stay below 65536 with the standard
// port mapping (7400 + 250 * domain + offsets).
inline constexpr int kMaxDomainId = 232;

// The domain to join: `explicit_id` if given, else $FZM_DOMAIN, else 0.
// Throws std::invalid_argument naming the source when the value is not an
// integer in [0, kMaxDomainId].
int resolve_domain_id(std::optional<int> explicit_id);

// Parses a domain id; throws std::invalid_argument mentioning `source`.
int parse_domain_id(std::string_view text, std::string_view source);

}  // namespace fzm::dds
