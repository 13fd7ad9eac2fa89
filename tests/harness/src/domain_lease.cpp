#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <random>
#include <stdexcept>

#include "fzm/dds/domain.hpp"
#include "fzm/testing/harness.hpp"

namespace fzm::testing {

namespace {
// Domain 0 is what people run by hand; tests keep off it.
constexpr int kFirstTestDomain = 1;
}  // namespace

DomainLease::DomainLease() {
  const std::string dir = "/tmp/fzm-test-domains";
  ::mkdir(dir.c_str(), 0777);
  // Start at a random id so parallel tests rarely contend for the same lock.
  std::random_device seed;
  const int span = dds::kMaxDomainId - kFirstTestDomain + 1;
  const int start = static_cast<int>(seed() % static_cast<unsigned>(span));
  for (int i = 0; i < span; ++i) {
    const int id = kFirstTestDomain + (start + i) % span;
    const std::string path = dir + "/" + std::to_string(id) + ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      id_ = id;
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw std::runtime_error("no free DDS domain id for the test");
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace fzm::testing
