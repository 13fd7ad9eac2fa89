#include "fzm/launcher/deployment.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "fzm/config/yaml.hpp"
#include "fzm/process/binaries.hpp"

namespace fzm::launcher {
namespace {

namespace fs = std::filesystem;
using Getenv = std::function<std::optional<std::string>(const std::string&)>;

std::optional<std::string> process_getenv(const std::string& name) {
  const char* value = std::getenv(name.c_str());
  if (value == nullptr) return std::nullopt;
  return std::string(value);
}

bool default_is_readable(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec) && ::access(path.c_str(), R_OK) == 0;
}

// Installed, every fzm program sits beside `fzm`: that directory, then $PATH
// (the lookup `fzm run` and the test harness use too).
std::optional<std::string> default_find_executable(const std::string& command) {
  return process::find_executable(command, {process::self_dir()});
}

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

// Walks the YAML tree with common/config's MapReader (keys checked up front),
// naming every error with file, line and field path.
class Parser {
 public:
  Parser(std::string file, const ParseOptions& options)
      : file_(std::move(file)), reader_(file_, &config::raise_as<DeploymentError>), options_(options) {
    if (!options_.getenv) options_.getenv = process_getenv;
    if (!options_.find_executable) options_.find_executable = default_find_executable;
    if (!options_.is_executable) options_.is_executable = process::is_executable;
    if (!options_.is_readable) options_.is_readable = default_is_readable;
    base_dir_ = fs::absolute(fs::path(file_)).parent_path();
  }

  Deployment parse(std::string_view text) {
    // Const: operator[] on a non-const node may add entries.
    const YAML::Node root = reader_.parse(text, "not valid YAML: ");
    if (!root.IsMap()) fail(root, "", "expected a mapping with a 'processes' list");
    config::MapReader top(reader_, root, "",
                          {"name", "domain", "profile", "env", "stop_grace_s", "processes"});

    Deployment d;
    d.file = file_;
    const YAML::Node name = top.find("name"), domain_node = top.find("domain"),
                     profile_node = top.find("profile"), env_node = top.find("env"),
                     grace_node = top.find("stop_grace_s");
    d.name = name ? name_of(name, "name") : fs::path(file_).stem().string();
    const int domain = domain_node ? domain_of(domain_node, "domain") : options_.default_domain;
    const std::string profile = profile_node ? profile_of(profile_node, "profile") : std::string();
    const auto env = env_node ? env_of(env_node, "env") : std::map<std::string, std::string>{};
    const auto grace =
        grace_node ? seconds_of(grace_node, "stop_grace_s", false) : std::chrono::milliseconds(3000);

    const YAML::Node processes = top.find("processes");
    if (!processes) fail(root, "processes", "missing: a deployment needs a list of processes");
    if (!processes.IsSequence() || processes.size() == 0) {
      fail(processes, "processes", "expected a non-empty list of processes");
    }
    std::set<std::string> names;
    for (std::size_t i = 0; i < processes.size(); ++i) {
      const YAML::Node node = processes[i];
      const std::string field = config::item("processes", i);
      ProcessSpec p = process_of(node, field, domain, profile, env, grace);
      if (!names.insert(p.name).second)
        fail(node["name"], field + ".name", "duplicate process name '" + p.name + "'");
      d.processes.push_back(std::move(p));
    }
    // A file that puts one process on a host puts every process on one: a
    // process without a host would run on no launcher, or on every one.
    for (const auto& p : d.processes) {
      if (!p.host.empty() && std::find(d.hosts.begin(), d.hosts.end(), p.host) == d.hosts.end())
        d.hosts.push_back(p.host);
    }
    if (!d.hosts.empty()) {
      for (std::size_t i = 0; i < d.processes.size(); ++i) {
        if (!d.processes[i].host.empty()) continue;
        fail(processes[i], config::item("processes", i) + " (" + d.processes[i].name + ").host",
             "missing: this file places its processes on hosts (" + join(d.hosts) +
                 "), so every process needs a host");
      }
    }
    d.file_processes = d.processes.size();
    return d;
  }

 private:
  ProcessSpec process_of(const YAML::Node& node, const std::string& field, int domain,
                         const std::string& profile, const std::map<std::string, std::string>& env,
                         std::chrono::milliseconds grace) {
    if (!node.IsMap()) fail(node, field, "expected a mapping with at least 'name' and 'command'");
    config::MapReader keys(reader_, node, field,
                           {"name", "host", "command", "args", "env", "domain", "profile", "required",
                            "service", "restart", "stop_grace_s", "heartbeat_timeout_s", "working_dir"});
    ProcessSpec p;
    p.line = line_of(node);
    p.name = name_of(keys.get("name"), keys.field("name"));
    // Past its name, a process's fields carry it: "processes[0] (sim).command".
    config::MapReader m(reader_, node, field + " (" + p.name + ")");
    if (const YAML::Node host = m.find("host")) p.host = name_of(host, m.field("host"));
    const YAML::Node command = m.get("command");
    p.command = string_of(command, m.field("command"));
    if (p.command.empty()) fail(command, m.field("command"), "empty");
    // A project program named by its name is swapped by the one rule
    // (FZM_<NAME>_BIN, fzm/process/binaries.hpp), as in fzm run and the tests:
    // its words come first, the file's args after them.
    std::string program = p.command;
    if (program.find('/') == std::string::npos && program.rfind("fzm", 0) == 0) {
      const std::string variable = process::override_variable(program);
      if (const auto value = options_.getenv(variable)) {
        std::vector<std::string> words;
        try {
          words = process::override_command_line(variable, *value);
        } catch (const std::invalid_argument& e) {
          fail(command, m.field("command"), e.what());
        }
        if (!words.empty()) {
          program = words.front();
          p.args.assign(words.begin() + 1, words.end());
        }
      }
    }
    p.executable = resolve_command(command, m.field("command"), program);
    if (const YAML::Node args = m.find("args")) {
      if (!args.IsSequence()) fail(args, m.field("args"), "expected a list of strings");
      for (std::size_t i = 0; i < args.size(); ++i)
        p.args.push_back(string_of(args[i], config::item(m.field("args"), i)));
    }
    p.env = env;
    if (const YAML::Node n = m.find("env")) {
      for (auto& [k, v] : env_of(n, m.field("env"))) p.env[k] = v;
    }
    const YAML::Node domain_node = m.find("domain"), profile_node = m.find("profile"),
                     required = m.find("required"), service = m.find("service"),
                     grace_node = m.find("stop_grace_s");
    p.domain = domain_node ? domain_of(domain_node, m.field("domain")) : domain;
    p.profile = profile_node ? profile_of(profile_node, m.field("profile")) : profile;
    p.required = required ? bool_of(required, m.field("required")) : true;
    p.service = service ? bool_of(service, m.field("service")) : true;
    if (const YAML::Node n = m.find("restart")) p.restart = restart_of(n, m.field("restart"));
    p.stop_grace = grace_node ? seconds_of(grace_node, m.field("stop_grace_s"), false) : grace;
    if (const YAML::Node n = m.find("heartbeat_timeout_s")) {
      p.heartbeat_timeout = seconds_of(n, m.field("heartbeat_timeout_s"), true);
      if (!p.service && p.heartbeat_timeout.count() > 0) {
        fail(n, m.field("heartbeat_timeout_s"), "only a service (service: true) sends heartbeats");
      }
    }
    if (const YAML::Node wd = m.find("working_dir")) {
      fs::path dir(string_of(wd, m.field("working_dir")));
      if (dir.is_relative()) dir = base_dir_ / dir;
      std::error_code ec;
      if (!fs::is_directory(dir, ec))
        fail(wd, m.field("working_dir"), "no such directory '" + dir.string() + "'");
      p.working_dir = dir.lexically_normal().string();
    }
    return p;
  }

  // `restart: never`, or a mapping with the policy and its back-off.
  RestartPolicy restart_of(const YAML::Node& node, const std::string& field) {
    RestartPolicy r;
    if (!node.IsMap()) {
      r.kind = policy_of(node, field);
      return r;
    }
    config::MapReader m(reader_, node, field,
                        {"policy", "limit", "backoff_s", "backoff_factor", "backoff_max_s"});
    if (!m.has("policy")) fail(node, m.field("policy"), "missing (never or on-failure)");
    r.kind = policy_of(m.get("policy"), m.field("policy"));
    if (r.kind == RestartKind::kNever) {
      for (const char* key : {"limit", "backoff_s", "backoff_factor", "backoff_max_s"}) {
        if (const YAML::Node n = m.find(key)) fail(n, m.field(key), "only meaningful with policy on-failure");
      }
      return r;
    }
    if (const YAML::Node n = m.find("limit")) {
      const double v = number_of(n, m.field("limit"));
      if (v < 0 || v != std::floor(v) || v > 1e6) fail(n, m.field("limit"), "expected a whole number >= 0");
      r.limit = static_cast<int>(v);
    }
    if (const YAML::Node n = m.find("backoff_s")) r.backoff = seconds_of(n, m.field("backoff_s"), true);
    if (const YAML::Node n = m.find("backoff_factor")) {
      r.backoff_factor = number_of(n, m.field("backoff_factor"));
      if (r.backoff_factor < 1.0 || r.backoff_factor > 100.0) {
        fail(n, m.field("backoff_factor"), "expected a number in [1, 100]");
      }
    }
    if (const YAML::Node n = m.find("backoff_max_s")) {
      r.backoff_max = seconds_of(n, m.field("backoff_max_s"), true);
    } else {
      r.backoff_max = std::max(r.backoff_max, r.backoff);
    }
    if (r.backoff_max < r.backoff) {
      fail(m.at("backoff_max_s"), m.field("backoff_max_s"), "must not be less than backoff_s");
    }
    return r;
  }

  RestartKind policy_of(const YAML::Node& node, const std::string& field) {
    const std::string kind = string_of(node, field);
    if (kind == "never") return RestartKind::kNever;
    if (kind == "on-failure") return RestartKind::kOnFailure;
    fail(node, field, "unknown policy '" + kind + "' (expected never or on-failure)");
  }

  std::string resolve_command(const YAML::Node& node, const std::string& field, const std::string& command) {
    if (command.find('/') != std::string::npos) {
      fs::path path(command);
      if (path.is_relative()) path = base_dir_ / path;
      const std::string s = path.lexically_normal().string();
      if (!options_.is_executable(s)) fail(node, field, "'" + s + "' is not an executable file");
      return s;
    }
    if (auto found = options_.find_executable(command)) return *found;
    fail(node, field, "'" + command + "' not found beside fzm or on PATH");
  }

  std::map<std::string, std::string> env_of(const YAML::Node& node, const std::string& field) {
    if (!node.IsMap()) fail(node, field, "expected a mapping of NAME: value");
    std::map<std::string, std::string> env;
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      const bool valid =
          !key.empty() && (std::isalpha(static_cast<unsigned char>(key[0])) || key[0] == '_') &&
          std::all_of(key.begin(), key.end(),
                      [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
      if (!kv.first.IsScalar() || !valid) fail(kv.first, field, "'" + key + "' is not a valid variable name");
      if (key == "FZM_DOMAIN") fail(kv.first, field + "." + key, "set the domain with 'domain:' instead");
      if (!env.emplace(key, string_of(kv.second, field + "." + key)).second) {
        fail(kv.first, field + "." + key, "given twice");
      }
    }
    return env;
  }

  std::string profile_of(const YAML::Node& node, const std::string& field) {
    fs::path path(string_of(node, field));
    if (path.empty()) return {};
    if (path.is_relative()) path = base_dir_ / path;
    const std::string s = path.lexically_normal().string();
    if (!options_.is_readable(s)) fail(node, field, "cannot read profile '" + s + "'");
    return s;
  }

  int domain_of(const YAML::Node& node, const std::string& field) {
    const double v = number_of(node, field);
    if (v < 0 || v > kMaxDomainId || v != std::floor(v)) {
      fail(node, field, "expected a whole number in [0, " + std::to_string(kMaxDomainId) + "]");
    }
    return static_cast<int>(v);
  }

  std::chrono::milliseconds seconds_of(const YAML::Node& node, const std::string& field, bool zero_ok) {
    const double v = number_of(node, field);
    if (v < 0 || (!zero_ok && v == 0) || v > 86400) {
      fail(node, field, std::string("expected seconds in ") + (zero_ok ? "[0" : "(0") + ", 86400]");
    }
    return std::chrono::milliseconds(static_cast<std::int64_t>(std::llround(v * 1000.0)));
  }

  std::string name_of(const YAML::Node& node, const std::string& field) {
    const std::string name = string_of(node, field);
    const bool valid =
        !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
          return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
        });
    if (!valid) fail(node, field, "'" + name + "' is not a name (1-64 of A-Z a-z 0-9 - _ .)");
    return name;
  }

  // Finite only: a NaN would pass every range check below.
  double number_of(const YAML::Node& node, const std::string& field) { return reader_.number(node, field); }

  bool bool_of(const YAML::Node& node, const std::string& field) {
    if (!node.IsScalar()) fail(node, field, "expected true or false");
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      fail(node, field, "expected true or false, got '" + node.Scalar() + "'");
    }
  }

  // A scalar with ${VAR} references expanded.
  std::string string_of(const YAML::Node& node, const std::string& field) {
    if (!node.IsScalar()) fail(node, field, "expected a string");
    try {
      return expand_variables(node.Scalar(), options_.getenv);
    } catch (const std::invalid_argument& e) {
      fail(node, field, e.what());
    }
  }

  static int line_of(const YAML::Node& node) { return config::line_of(node); }

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field, const std::string& message) const {
    reader_.fail(node, field, message);
  }

  std::string file_;
  config::Reader reader_;
  ParseOptions options_;
  fs::path base_dir_;
};

}  // namespace

std::chrono::milliseconds RestartPolicy::delay(int n) const {
  double ms = static_cast<double>(backoff.count());
  for (int i = 1; i < n && ms < static_cast<double>(backoff_max.count()); ++i) ms *= backoff_factor;
  ms = std::min(ms, static_cast<double>(backoff_max.count()));
  return std::chrono::milliseconds(static_cast<std::int64_t>(std::llround(ms)));
}

const char* to_string(RestartKind kind) {
  return kind == RestartKind::kNever ? "never" : "on-failure";
}

std::vector<std::string> ProcessSpec::argv() const {
  std::vector<std::string> out{executable};
  if (service && !profile.empty()) {
    out.emplace_back("--profile");
    out.push_back(profile);
  }
  out.insert(out.end(), args.begin(), args.end());
  return out;
}

std::map<std::string, std::string> ProcessSpec::environment() const {
  auto out = env;
  out["FZM_DOMAIN"] = std::to_string(domain);
  if (!profile.empty()) out["FZM_PROFILE"] = profile;
  out["FZM_LAUNCH_NAME"] = name;
  return out;
}

std::string expand_variables(std::string_view text, const Getenv& getenv) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '$') {
      out += text[i];
      continue;
    }
    if (i + 1 < text.size() && text[i + 1] == '$') {
      out += '$';
      ++i;
      continue;
    }
    if (i + 1 >= text.size() || text[i + 1] != '{') {
      throw std::invalid_argument("a '$' must start ${NAME} (write $$ for a literal '$')");
    }
    const auto close = text.find('}', i + 2);
    if (close == std::string_view::npos) throw std::invalid_argument("unterminated ${ reference");
    const std::string_view ref = text.substr(i + 2, close - i - 2);
    const auto sep = ref.find(":-");
    const std::string name(ref.substr(0, sep));
    if (name.empty()) throw std::invalid_argument("empty ${} reference");
    auto value = getenv(name);
    if (!value || (value->empty() && sep != std::string_view::npos)) {
      if (sep == std::string_view::npos) {
        throw std::invalid_argument("environment variable " + name + " is not set (write ${" + name +
                                    ":-default} for a default)");
      }
      value = std::string(ref.substr(sep + 2));
    }
    out += *value;
    i = close;
  }
  return out;
}

Deployment select_host(Deployment d, const std::string& option, const std::string& fzm_host, bool check) {
  d.file_processes = d.processes.size();
  if (d.hosts.empty()) {
    if (!option.empty()) {
      throw DeploymentError(d.file, 0, "--host",
                            "'" + option + "': this file names no hosts (no process has 'host:'); every " +
                                "host runs all of it, so leave --host out");
    }
    return d;  // $FZM_HOST is a default for files that name hosts
  }
  const std::string& host = option.empty() ? fzm_host : option;
  if (host.empty()) {
    if (check) return d;  // the whole plan, every process with its host
    throw DeploymentError(d.file, 0, "--host",
                          "missing: this file places its processes on hosts (" + join(d.hosts) +
                              "); say which this is with --host NAME or $FZM_HOST");
  }
  if (std::find(d.hosts.begin(), d.hosts.end(), host) == d.hosts.end()) {
    throw DeploymentError(d.file, 0, option.empty() ? "$FZM_HOST" : "--host",
                          "unknown host '" + host + "' (the file's hosts: " + join(d.hosts) + ")");
  }
  std::erase_if(d.processes, [&host](const ProcessSpec& p) { return p.host != host; });
  d.host = host;
  return d;
}

Deployment parse_deployment(std::string_view text, const std::string& file, const ParseOptions& options) {
  return Parser(file, options).parse(text);
}

Deployment load_deployment(const std::string& file, const ParseOptions& options) {
  return parse_deployment(config::read_text_as<DeploymentError>(file), file, options);
}

}  // namespace fzm::launcher

namespace fzm::launcher {

std::string describe_deployment(const Deployment& d) {
  const auto plural = [](std::size_t n) { return std::to_string(n) + " process" + (n == 1 ? "" : "es"); };
  std::string out = "deployment " + d.name + " (" + d.file + "): ";
  if (d.host.empty()) {
    out += plural(d.processes.size()) + "\n";
  } else {
    out += plural(d.processes.size()) + " on host " + d.host + " (of " + plural(d.file_processes) + ")\n";
  }
  if (!d.hosts.empty()) out += "  hosts: " + join(d.hosts) + "\n";
  for (const auto& p : d.processes) {
    out += "  " + p.name + (p.required ? " (required)" : " (optional)") +
           (p.host.empty() ? "" : ", host " + p.host) + ", line " + std::to_string(p.line) + "\n";
    out += "    argv:";
    for (const auto& a : p.argv()) out += " " + a;
    out += "\n    domain: " + std::to_string(p.domain) +
           (p.profile.empty() ? "" : ", profile: " + p.profile) +
           (p.service ? ", service" : ", plain program") + "\n";
    out += "    restart: " + std::string(to_string(p.restart.kind));
    if (p.restart.kind == RestartKind::kOnFailure) {
      out += ", limit " + std::to_string(p.restart.limit) + ", back-off " +
             std::to_string(p.restart.backoff.count()) + " ms x" +
             std::to_string(p.restart.backoff_factor).substr(0, 4) + " up to " +
             std::to_string(p.restart.backoff_max.count()) + " ms";
    }
    out += "; stop grace " + std::to_string(p.stop_grace.count()) + " ms\n";
  }
  return out;
}

}  // namespace fzm::launcher
