#include "fzm/dds/domain_lease.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <random>
#include <stdexcept>

#include "fzm/dds/domain.hpp"

namespace fzm::dds {

namespace {
// Domain 0 is what people run by hand; leases keep off it.
constexpr int kFirstLeasedDomain = 1;
constexpr const char* kLockDir = "/tmp/fzm-test-domains";
}  // namespace

DomainLease::DomainLease() {
  ::mkdir(kLockDir, 0777);
  // Start at a random id so parallel leases rarely contend for the same lock.
  std::random_device seed;
  const int span = kMaxDomainId - kFirstLeasedDomain + 1;
  const int start = static_cast<int>(seed() % static_cast<unsigned>(span));
  for (int i = 0; i < span; ++i) {
    const int id = kFirstLeasedDomain + (start + i) % span;
    const std::string path = std::string(kLockDir) + "/" + std::to_string(id) + ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      id_ = id;
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw std::runtime_error(std::string("no free DDS domain id (every lock under ") + kLockDir + " is held)");
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace fzm::dds
