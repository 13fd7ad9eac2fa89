#pragma once
// The logger's progress file: how many samples it has taken from DDS and how
// many of those it has committed, kept current in a small memory-mapped file
// so that the two counts can be read while it runs and after it was killed
// (a SIGKILL cannot stop the kernel from keeping the mapped page). With the
// database's own count it splits what a crash cost into the logger's share
// (taken, not committed: bounded, docs/logger.md "What a crash can lose")
// and what never reached it (still in a writer's history or in transit).

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

namespace fzm::logger {

namespace detail {
struct ProgressPage;  // the mapped layout (progress.cpp)
}  // namespace detail

struct Progress {
  std::uint64_t taken = 0;      // samples handed from the DDS readers to the store
  std::uint64_t committed = 0;  // of those, in committed transactions
  std::int64_t pid = 0;         // the logger that kept it
};

class ProgressFile {
 public:
  // Creates (or truncates) `path` and maps it; throws StoreError.
  explicit ProgressFile(const std::string& path);
  ~ProgressFile();
  ProgressFile(const ProgressFile&) = delete;
  ProgressFile& operator=(const ProgressFile&) = delete;

  // Thread-safe, lock-free: a store to the mapped page, no system call.
  void add_taken(std::uint64_t n) noexcept;
  void set_committed(std::uint64_t total) noexcept;

 private:
  detail::ProgressPage* page_ = nullptr;
};

// Reads a progress file (of a live or a dead logger). nullopt when the file
// does not exist or is not a progress file.
std::optional<Progress> read_progress(const std::string& path);

}  // namespace fzm::logger
