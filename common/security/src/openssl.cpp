#include "fzm/security/openssl.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iterator>

#include "fzm/process/child.hpp"

namespace fzm::security {

OpensslResult run_openssl(const std::vector<std::string>& args, const std::filesystem::path& cwd) {
  const char* bin = std::getenv("FZM_OPENSSL");
  process::Spec spec;
  spec.argv.emplace_back(bin != nullptr && *bin != '\0' ? bin : "openssl");
  spec.argv.insert(spec.argv.end(), args.begin(), args.end());
  spec.working_dir = cwd.string();
  char name[] = "/tmp/fzm-openssl-XXXXXX";
  const int fd = ::mkstemp(name);
  if (fd < 0) throw SecurityError("cannot create a temporary file for openssl's output");
  ::close(fd);
  spec.output = process::Output::kFile;
  spec.output_file = name;
  OpensslResult result;
  try {
    auto child = process::Child::spawn(spec);
    const auto status = child.wait_for(std::chrono::seconds(60));
    if (!status) {
      child.terminate();
      std::filesystem::remove(name);
      throw SecurityError("openssl did not end within 60 s");
    }
    result.exit_code = status->shell_code();
  } catch (const std::system_error& e) {
    std::filesystem::remove(name);
    throw SecurityError(std::string("cannot run openssl: ") + e.what());
  }
  std::ifstream in(name);
  result.output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  std::filesystem::remove(name);
  return result;
}

std::string openssl(const std::vector<std::string>& args, const std::string& what,
                    const std::filesystem::path& cwd) {
  auto r = run_openssl(args, cwd);
  if (r.exit_code != 0) throw SecurityError(what + ": openssl failed: " + r.output);
  return r.output;
}

}  // namespace fzm::security
