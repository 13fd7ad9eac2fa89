// libFuzzer target: the launcher's deployment files (deploy/launcher). The
// environment and the file system are stubbed so a run depends on the input
// alone.
#include <cstdint>
#include <string>

#include "fzm/config/error.hpp"
#include "fzm/launcher/deployment.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fzm::launcher::ParseOptions options;
  options.getenv = [](const std::string& name) -> std::optional<std::string> {
    if (name == "HOME") return std::string("/home/fuzz");
    return std::nullopt;
  };
  options.find_executable = [](const std::string& command) -> std::optional<std::string> {
    if (command.rfind("fzm", 0) == 0) return "/usr/bin/" + command;
    return std::nullopt;
  };
  options.is_executable = [](const std::string& path) { return path.rfind("/usr/bin/", 0) == 0; };
  options.is_readable = [](const std::string& path) { return path.size() > 5; };
  try {
    const auto d = fzm::launcher::parse_deployment(text, FZM_SOURCE_DIR "/deploy/fuzz.yaml", options);
    (void)fzm::launcher::describe_deployment(d);
    for (const auto& p : d.processes) {
      (void)p.argv();
      (void)p.environment();
      for (int n = 1; n < 40; ++n) (void)p.restart.delay(n);
    }
  } catch (const fzm::config::ConfigError&) {
  }
  return 0;
}
