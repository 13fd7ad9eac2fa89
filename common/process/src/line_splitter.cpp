#include "fzm/process/line_splitter.hpp"

#include <unistd.h>

#include <array>
#include <cerrno>

namespace fzm::process {

void LineSplitter::feed(std::string_view bytes) {
  while (!bytes.empty()) {
    const auto nl = bytes.find('\n');
    if (nl == std::string_view::npos) {
      partial_.append(bytes);
      return;
    }
    if (partial_.empty()) {
      sink_(bytes.substr(0, nl));
    } else {
      partial_.append(bytes.substr(0, nl));
      sink_(partial_);
      partial_.clear();
    }
    bytes.remove_prefix(nl + 1);
  }
}

void LineSplitter::flush() {
  if (!partial_.empty()) {
    sink_(partial_);
    partial_.clear();
  }
}

bool LineSplitter::read_from(int fd) {
  std::array<char, 4096> buffer{};
  for (;;) {
    const ssize_t n = ::read(fd, buffer.data(), buffer.size());
    if (n > 0) {
      feed(std::string_view(buffer.data(), static_cast<std::size_t>(n)));
      continue;
    }
    if (n == 0) {
      flush();
      return false;
    }
    if (errno == EINTR) continue;
    return errno == EAGAIN || errno == EWOULDBLOCK;
  }
}

}  // namespace fzm::process
