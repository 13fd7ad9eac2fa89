#pragma once
// Splits a byte stream (a child's output pipe) into lines.

#include <functional>
#include <string>
#include <string_view>

namespace fzm::process {

class LineSplitter {
 public:
  using Sink = std::function<void(std::string_view line)>;
  explicit LineSplitter(Sink sink) : sink_(std::move(sink)) {}
  // Feeds bytes; calls the sink once per complete line (without '\n').
  void feed(std::string_view bytes);
  // Emits a trailing partial line, if any.
  void flush();
  // Reads what is available from a non-blocking fd. False at end of file.
  bool read_from(int fd);

 private:
  Sink sink_;
  std::string partial_;
};

}  // namespace fzm::process
