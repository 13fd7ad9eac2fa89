#pragma once
/// @file
/// The openssl command-line tool, the one place this library's cryptography
/// happens (keys, certificates, S/MIME signatures and their verification).

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace fzm::security {

class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OpensslResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs `openssl ARGS...` (the binary on PATH, or $FZM_OPENSSL) in `cwd`
// (empty: the current directory), up to 60 s. Throws SecurityError when it
// cannot be started or does not end.
OpensslResult run_openssl(const std::vector<std::string>& args, const std::filesystem::path& cwd = {});

// run_openssl, throwing SecurityError with `what` and openssl's output when
// it fails. Returns its output.
std::string openssl(const std::vector<std::string>& args, const std::string& what,
                    const std::filesystem::path& cwd = {});

}  // namespace fzm::security
