#pragma once
// SIGINT/SIGTERM handling without async-signal-unsafe work: the signals are
// blocked in every thread (the mask is inherited by threads created later,
// so construct this first in main, before any DDS entity), and one thread
// receives them with sigwait and wakes whoever waits.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stop_token>
#include <thread>

namespace fzm::app {

class ShutdownSignal {
 public:
  ShutdownSignal();
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  bool requested() const { return requested_.load(); }
  // The signal that asked for shutdown (0 when request() was called).
  int signal_number() const { return signal_.load(); }
  void request();
  // Requested together with the signal: for long work (fzm-sim's OctoMap)
  // that checks a std::stop_token rather than this object.
  std::stop_token stop_token() const { return source_.get_token(); }
  // True when shutdown was requested before the timeout.
  bool wait_for(std::chrono::nanoseconds timeout);
  void wait();

 private:
  std::atomic<bool> requested_{false};
  std::atomic<int> signal_{0};
  std::mutex mutex_;
  std::condition_variable cv_;
  std::stop_source source_;
  std::thread waiter_;
};

}  // namespace fzm::app
