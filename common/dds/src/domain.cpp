#include "fzm/dds/domain.hpp"

#include <charconv>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace fzm::dds {

int parse_domain_id(std::string_view text, std::string_view source) {
  int value = -1;
  const auto* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc{} || ptr != end || value < 0 || value > kMaxDomainId) {
    throw std::invalid_argument(std::string(source) + ": domain id must be an integer in [0, " +
                                std::to_string(kMaxDomainId) + "], got '" + std::string(text) + "'");
  }
  return value;
}

int resolve_domain_id(std::optional<int> explicit_id) {
  if (explicit_id) {
    if (*explicit_id < 0 || *explicit_id > kMaxDomainId) {
      throw std::invalid_argument("--domain must be in [0, " + std::to_string(kMaxDomainId) + "], got " +
                                  std::to_string(*explicit_id));
    }
    return *explicit_id;
  }
  if (const char* env = std::getenv("FZM_DOMAIN"); env != nullptr && *env != '\0') {
    return parse_domain_id(env, "FZM_DOMAIN");
  }
  return 0;
}

}  // namespace fzm::dds
