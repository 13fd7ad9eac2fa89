#pragma once
// The text of every IDL contract, embedded at build time, so tools can store
// and export schemas (the logger's database, MCAP "omgidl") without the
// source tree.

#include <string_view>
#include <vector>

namespace fzm::msg {

struct IdlSource {
  std::string_view file;  // "mobile" for idl/mobile.idl
  std::string_view text;
};

// All IDL files, in dependency order (common first).
const std::vector<IdlSource>& idl_sources();

}  // namespace fzm::msg
