#pragma once
/// @file
/// A DDS domain id no other fzm test or `fzm run` uses at the same time: an
/// exclusive flock() on /tmp/fzm-test-domains/<id>.lock, held for the
/// lease's life. The descriptor is close-on-exec, so children started with
/// the id do not hold the lock after the lease ends.
///
///   fzm::dds::DomainLease lease;                  // throws when every id is taken
///   spec.env["FZM_DOMAIN"] = lease.str();

#include <string>

namespace fzm::dds {

class DomainLease {
 public:
  /// Leases a free id in [1, kMaxDomainId] (domain 0 is what people run by
  /// hand), starting at a random one so parallel leases rarely contend.
  /// Throws std::runtime_error when none is free.
  DomainLease();
  ~DomainLease();
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;

  int id() const { return id_; }
  std::string str() const { return std::to_string(id_); }

 private:
  int id_ = -1;
  int fd_ = -1;
};

}  // namespace fzm::dds
