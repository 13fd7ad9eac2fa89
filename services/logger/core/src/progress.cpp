#include "fzm/logger/progress.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <new>

#include "fzm/logger/store.hpp"

namespace fzm::logger::detail {

// The file's layout: magic and pid, then the two counters on their own cache
// lines, so the readers' and the writer thread's stores do not share one.
struct ProgressPage {
  char magic[8];
  std::int64_t pid;
  alignas(64) std::atomic<std::uint64_t> taken;
  alignas(64) std::atomic<std::uint64_t> committed;
};

}  // namespace fzm::logger::detail

namespace fzm::logger {

namespace {
constexpr char kMagic[8] = {'F', 'Z', 'M', 'L', 'O', 'G', 'P', '1'};
constexpr std::size_t kPageBytes = 4096;
}  // namespace

using detail::ProgressPage;
static_assert(sizeof(ProgressPage) <= kPageBytes);
static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "a mapped counter must be lock-free");

ProgressFile::ProgressFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw StoreError("cannot create the progress file " + path + ": " + std::strerror(errno));
  if (::ftruncate(fd, kPageBytes) != 0) {
    const int e = errno;
    ::close(fd);
    throw StoreError("cannot size the progress file " + path + ": " + std::strerror(e));
  }
  void* map = ::mmap(nullptr, kPageBytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  const int e = errno;
  ::close(fd);  // the mapping keeps the file
  if (map == MAP_FAILED) throw StoreError("cannot map the progress file " + path + ": " + std::strerror(e));
  page_ = new (map) ProgressPage{};
  page_->pid = ::getpid();
  page_->taken.store(0, std::memory_order_relaxed);
  page_->committed.store(0, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  std::memcpy(page_->magic, kMagic, sizeof kMagic);  // last: a reader sees a whole header or none
}

ProgressFile::~ProgressFile() {
  if (page_ != nullptr) ::munmap(page_, kPageBytes);
}

void ProgressFile::add_taken(std::uint64_t n) noexcept {
  page_->taken.fetch_add(n, std::memory_order_relaxed);
}

void ProgressFile::set_committed(std::uint64_t total) noexcept {
  page_->committed.store(total, std::memory_order_release);
}

std::optional<Progress> read_progress(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  struct stat st {};
  if (::fstat(fd, &st) != 0 || st.st_size < static_cast<off_t>(kPageBytes)) {
    ::close(fd);  // shorter than a page: not one of ours (and reading past its end would fault)
    return std::nullopt;
  }
  void* map = ::mmap(nullptr, kPageBytes, PROT_READ, MAP_SHARED, fd, 0);
  ::close(fd);
  if (map == MAP_FAILED) return std::nullopt;
  const auto* page = static_cast<const ProgressPage*>(map);
  std::optional<Progress> out;
  if (std::memcmp(page->magic, kMagic, sizeof kMagic) == 0) {
    // committed first: it never exceeds the taken count read after it.
    const auto committed = page->committed.load(std::memory_order_acquire);
    out = Progress{page->taken.load(std::memory_order_relaxed), committed, page->pid};
  }
  ::munmap(map, kPageBytes);
  return out;
}

}  // namespace fzm::logger
