#include "fzm/contract/qos.hpp"

#include <sstream>

namespace fzm::contract {

std::string QosSpec::describe() const {
  std::ostringstream out;
  out << (reliable ? "reliable" : "best-effort") << ", " << (transient_local ? "transient-local" : "volatile")
      << ", ";
  if (depth == 0) {
    out << "keep-all";
  } else {
    out << "keep-last " << depth;
  }
  if (deadline.count() > 0) out << ", deadline " << deadline.count() << " ms";
  if (liveliness_lease.count() > 0) out << ", liveliness lease " << liveliness_lease.count() << " ms";
  return out.str();
}

}  // namespace fzm::contract
