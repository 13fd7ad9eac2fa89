#include "fzm/logger/contracts.hpp"

#include "fzm/msg/idl_sources.hpp"

namespace fzm::logger {

const std::vector<IdlFile>& contract_files() {
  static const std::vector<IdlFile> files = [] {
    std::vector<IdlFile> out;
    for (const auto& s : fzm::msg::idl_sources()) out.push_back({std::string(s.file), std::string(s.text)});
    return out;
  }();
  return files;
}

const TypeRegistry& contract_registry() {
  static const TypeRegistry registry = parse_all(contract_files());
  return registry;
}

}  // namespace fzm::logger
