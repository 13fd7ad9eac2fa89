// The deployment file parser: what it accepts, and that every refusal names
// the file, the line and the field.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "fzm/launcher/deployment.hpp"

namespace fzm::launcher {
namespace {

// Commands resolve to /bin/<name>; only paths listed in `executables` exist.
ParseOptions fake_options(std::map<std::string, std::string> env = {}) {
  ParseOptions o;
  o.default_domain = 7;
  o.getenv = [env](const std::string& name) -> std::optional<std::string> {
    if (auto it = env.find(name); it != env.end()) return it->second;
    return std::nullopt;
  };
  o.find_executable = [](const std::string& command) -> std::optional<std::string> {
    if (command == "missing-program") return std::nullopt;
    return "/bin/" + command;
  };
  o.is_executable = [](const std::string& path) {
    return path == "/opt/fzm/bin/tool" || path == "/srv/d/helper";
  };
  o.is_readable = [](const std::string& path) {
    return path == "/srv/d/profile.xml" || path == "/etc/p.xml";
  };
  return o;
}

Deployment parse(const std::string& text, std::map<std::string, std::string> env = {}) {
  return parse_deployment(text, "/srv/d/test.yaml", fake_options(std::move(env)));
}

// Parses `text`, expecting a DeploymentError at `line` about `field`.
DeploymentError refused(const std::string& text) {
  try {
    parse(text);
  } catch (const DeploymentError& e) {
    EXPECT_EQ(e.file(), "/srv/d/test.yaml");
    EXPECT_NE(std::string(e.what()).find("/srv/d/test.yaml"), std::string::npos) << e.what();
    return e;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return DeploymentError("", 0, "", "");
}

TEST(DeploymentParse, MinimalProcessGetsDefaults) {
  const auto d = parse("processes:\n  - name: sim\n    command: fzm-sim\n");
  EXPECT_EQ(d.name, "test");  // the file's stem
  ASSERT_EQ(d.processes.size(), 1u);
  const auto& p = d.processes[0];
  EXPECT_EQ(p.name, "sim");
  EXPECT_EQ(p.executable, "/bin/fzm-sim");
  EXPECT_EQ(p.domain, 7);
  EXPECT_TRUE(p.required);
  EXPECT_TRUE(p.service);
  EXPECT_EQ(p.restart.kind, RestartKind::kNever);
  EXPECT_EQ(p.stop_grace, std::chrono::milliseconds(3000));
  EXPECT_EQ(p.line, 2);
  EXPECT_EQ(p.argv(), std::vector<std::string>{"/bin/fzm-sim"});
  const auto env = p.environment();
  EXPECT_EQ(env.at("FZM_DOMAIN"), "7");
  EXPECT_EQ(env.at("FZM_LAUNCH_NAME"), "sim");
  EXPECT_FALSE(env.contains("FZM_PROFILE"));
}

TEST(DeploymentParse, FullFileWithOverrides) {
  const auto d = parse(R"(name: office
domain: 12
profile: profile.xml
env: {LEVEL: info, SHARED: "1"}
stop_grace_s: 1.5
processes:
  - name: sim
    command: ./helper
    args: [--scenario, "${SCEN:-office}", "$$HOME"]
    env: {LEVEL: debug}
  - name: nav
    command: /opt/fzm/bin/tool
    domain: 3
    profile: /etc/p.xml
    required: false
    service: true
    restart: {policy: on-failure, limit: 5, backoff_s: 0.25, backoff_factor: 3, backoff_max_s: 2}
    stop_grace_s: 0.5
    heartbeat_timeout_s: 4
  - name: plain
    command: sleep
    args: ["10"]
    service: false
    restart: on-failure
)");
  EXPECT_EQ(d.name, "office");
  ASSERT_EQ(d.processes.size(), 3u);
  const auto& sim = d.processes[0];
  EXPECT_EQ(sim.executable, "/srv/d/helper");
  EXPECT_EQ(sim.domain, 12);
  EXPECT_EQ(sim.profile, "/srv/d/profile.xml");
  EXPECT_EQ(sim.args, (std::vector<std::string>{"--scenario", "office", "$HOME"}));
  EXPECT_EQ(sim.argv(), (std::vector<std::string>{"/srv/d/helper", "--profile", "/srv/d/profile.xml",
                                                  "--scenario", "office", "$HOME"}));
  EXPECT_EQ(sim.env.at("LEVEL"), "debug");
  EXPECT_EQ(sim.env.at("SHARED"), "1");
  EXPECT_EQ(sim.environment().at("FZM_PROFILE"), "/srv/d/profile.xml");
  EXPECT_EQ(sim.stop_grace, std::chrono::milliseconds(1500));

  const auto& nav = d.processes[1];
  EXPECT_EQ(nav.domain, 3);
  EXPECT_EQ(nav.profile, "/etc/p.xml");
  EXPECT_FALSE(nav.required);
  EXPECT_EQ(nav.restart.kind, RestartKind::kOnFailure);
  EXPECT_EQ(nav.restart.limit, 5);
  EXPECT_EQ(nav.restart.backoff, std::chrono::milliseconds(250));
  EXPECT_EQ(nav.restart.backoff_max, std::chrono::milliseconds(2000));
  EXPECT_EQ(nav.stop_grace, std::chrono::milliseconds(500));
  EXPECT_EQ(nav.heartbeat_timeout, std::chrono::milliseconds(4000));

  const auto& plain = d.processes[2];
  EXPECT_EQ(plain.restart.kind, RestartKind::kOnFailure);
  EXPECT_EQ(plain.restart.limit, 3);
  // A plain program gets the profile only through FZM_PROFILE, not as an option.
  EXPECT_EQ(plain.argv(), (std::vector<std::string>{"/bin/sleep", "10"}));
}

TEST(DeploymentParse, EnvironmentVariablesExpandInCommandAndArgs) {
  const auto d = parse("processes:\n  - name: a\n    command: ${TOOL}\n    args: [\"x${N}y\"]\n",
                       {{"TOOL", "/opt/fzm/bin/tool"}, {"N", "42"}});
  EXPECT_EQ(d.processes[0].executable, "/opt/fzm/bin/tool");
  EXPECT_EQ(d.processes[0].args[0], "x42y");
}

// FZM_<NAME>_BIN swaps a project program named by its name, as in fzm run and
// the tests: split as a shell would, its words before the file's args.
TEST(DeploymentParse, ProjectProgramsTakeTheOverrideRule) {
  const std::string text =
      "processes:\n"
      "  - name: nav\n"
      "    command: fzm-navigator\n"
      "    args: [--x]\n"
      "  - name: other\n"
      "    command: sleep\n"
      "    args: ['1']\n";
  const auto d =
      parse(text, {{"FZM_NAVIGATOR_BIN", "\"/opt/fzm/bin/tool\" --name 'a b'"}, {"FZM_SLEEP_BIN", "x"}});
  EXPECT_EQ(d.processes[0].executable, "/opt/fzm/bin/tool");
  EXPECT_EQ(d.processes[0].args, (std::vector<std::string>{"--name", "a b", "--x"}));
  EXPECT_EQ(d.processes[1].executable, "/bin/sleep") << "not a project program: no override";
  EXPECT_EQ(parse(text, {{"FZM_NAVIGATOR_BIN", "  "}}).processes[0].executable, "/bin/fzm-navigator");
  try {
    parse(text, {{"FZM_NAVIGATOR_BIN", "'unterminated"}});
    ADD_FAILURE() << "accepted an unterminated quote";
  } catch (const DeploymentError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("$FZM_NAVIGATOR_BIN"), std::string::npos) << e.what();
  }
}

// One file for the whole system: `host:` per process, each host's launcher
// runs its own (fzm launch --host NAME, default $FZM_HOST).
const std::string kHosted =
    "processes:\n"
    "  - name: ds\n"
    "    host: a\n"
    "    command: fastdds\n"
    "    args: [discovery, -i, \"0\"]\n"
    "    service: false\n"
    "  - name: nav\n"
    "    host: b\n"
    "    command: fzm-navigator\n"
    "  - name: sim\n"
    "    host: a\n"
    "    command: fzm-sim\n";

TEST(DeploymentHosts, FileListsItsHostsInOrder) {
  const auto d = parse(kHosted);
  EXPECT_EQ(d.hosts, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(d.processes[0].host, "a");
  EXPECT_EQ(d.processes[1].host, "b");
  EXPECT_TRUE(d.host.empty());
  EXPECT_EQ(d.file_processes, 3u);
  // A file without host: keys names none, and its processes none.
  const auto plain = parse("processes:\n  - name: sim\n    command: fzm-sim\n");
  EXPECT_TRUE(plain.hosts.empty());
  EXPECT_TRUE(plain.processes[0].host.empty());
}

TEST(DeploymentHosts, HostSelectsItsProcessesInFileOrder) {
  const auto a = select_host(parse(kHosted), "a", "", false);
  EXPECT_EQ(a.host, "a");
  ASSERT_EQ(a.processes.size(), 2u);
  EXPECT_EQ(a.processes[0].name, "ds");
  EXPECT_EQ(a.processes[1].name, "sim");
  EXPECT_EQ(a.file_processes, 3u);
  const auto b = select_host(parse(kHosted), "b", "a", false);  // --host wins over $FZM_HOST
  ASSERT_EQ(b.processes.size(), 1u);
  EXPECT_EQ(b.processes[0].name, "nav");
  // $FZM_HOST is the default.
  const auto env = select_host(parse(kHosted), "", "b", false);
  EXPECT_EQ(env.host, "b");
  ASSERT_EQ(env.processes.size(), 1u);
  // A process that is not a service (the Discovery Server) gets no --profile.
  EXPECT_FALSE(a.processes[0].service);
}

TEST(DeploymentHosts, HostIsRequiredExceptForCheck) {
  try {
    select_host(parse(kHosted), "", "", false);
    FAIL() << "a hosted file ran without a host";
  } catch (const DeploymentError& e) {
    EXPECT_EQ(e.file(), "/srv/d/test.yaml");
    EXPECT_EQ(e.field(), "--host");
    EXPECT_NE(e.problem().find("(a, b)"), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find("$FZM_HOST"), std::string::npos) << e.what();
  }
  // --check without a host: the whole plan, each process with its host.
  const auto all = select_host(parse(kHosted), "", "", true);
  EXPECT_EQ(all.processes.size(), 3u);
  EXPECT_TRUE(all.host.empty());
  const std::string plan = describe_deployment(all);
  EXPECT_NE(plan.find("hosts: a, b"), std::string::npos) << plan;
  EXPECT_NE(plan.find("ds (required), host a, line 2"), std::string::npos) << plan;
  EXPECT_NE(plan.find("nav (required), host b, line 7"), std::string::npos) << plan;
  // --check --host: that host's part, and how much of the file it is.
  const std::string part = describe_deployment(select_host(parse(kHosted), "b", "", true));
  EXPECT_NE(part.find("1 process on host b (of 3 processes)"), std::string::npos) << part;
  EXPECT_EQ(part.find("sim"), std::string::npos) << part;
}

TEST(DeploymentHosts, UnknownHostListsTheFilesHosts) {
  for (const auto& [option, env, field] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"d", "", "--host"}, {"", "d", "$FZM_HOST"}}) {
    for (bool check : {false, true}) {
      try {
        select_host(parse(kHosted), option, env, check);
        ADD_FAILURE() << "host d accepted";
      } catch (const DeploymentError& e) {
        EXPECT_EQ(e.field(), field);
        EXPECT_NE(e.problem().find("unknown host 'd' (the file's hosts: a, b)"), std::string::npos)
            << e.what();
      }
    }
  }
}

TEST(DeploymentHosts, FileWithoutHostsRefusesHostOptionButIgnoresFzmHost) {
  const std::string text = "processes:\n  - name: sim\n    command: fzm-sim\n";
  try {
    select_host(parse(text), "a", "", false);
    FAIL() << "--host accepted for a file without hosts";
  } catch (const DeploymentError& e) {
    EXPECT_EQ(e.field(), "--host");
    EXPECT_NE(e.problem().find("names no hosts"), std::string::npos) << e.what();
  }
  // $FZM_HOST set on a machine for its hosted files does not stop a plain one.
  const auto d = select_host(parse(text), "", "a", false);
  EXPECT_EQ(d.processes.size(), 1u);
  EXPECT_TRUE(d.host.empty());
  EXPECT_EQ(describe_deployment(d).find("host"), std::string::npos) << describe_deployment(d);
}

TEST(DeploymentHosts, HostTakesVariables) {
  const auto d = parse("processes:\n  - name: sim\n    host: ${SIM_HOST:-a}\n    command: fzm-sim\n",
                       {{"SIM_HOST", "robot-1"}});
  EXPECT_EQ(d.hosts, std::vector<std::string>{"robot-1"});
}

TEST(RestartPolicyDelay, GrowsByFactorAndCaps) {
  RestartPolicy r;
  r.kind = RestartKind::kOnFailure;
  r.backoff = std::chrono::milliseconds(100);
  r.backoff_factor = 2.0;
  r.backoff_max = std::chrono::milliseconds(500);
  EXPECT_EQ(r.delay(1), std::chrono::milliseconds(100));
  EXPECT_EQ(r.delay(2), std::chrono::milliseconds(200));
  EXPECT_EQ(r.delay(3), std::chrono::milliseconds(400));
  EXPECT_EQ(r.delay(4), std::chrono::milliseconds(500));
  EXPECT_EQ(r.delay(40), std::chrono::milliseconds(500));
}

TEST(ExpandVariables, DefaultsEscapesAndErrors) {
  auto env = [](const std::string& n) -> std::optional<std::string> {
    if (n == "SET") return std::string("v");
    if (n == "EMPTY") return std::string();
    return std::nullopt;
  };
  EXPECT_EQ(expand_variables("a${SET}b", env), "avb");
  EXPECT_EQ(expand_variables("${UNSET:-d}", env), "d");
  EXPECT_EQ(expand_variables("${EMPTY:-d}", env), "d");
  EXPECT_EQ(expand_variables("${EMPTY}", env), "");
  EXPECT_EQ(expand_variables("$$x", env), "$x");
  EXPECT_THROW(expand_variables("${UNSET}", env), std::invalid_argument);
  EXPECT_THROW(expand_variables("$SET", env), std::invalid_argument);
  EXPECT_THROW(expand_variables("${SET", env), std::invalid_argument);
}

// Each refusal: the text, the line and the field it must name.
struct BadCase {
  const char* label;
  const char* text;
  int line;
  const char* field;
  const char* message_part;
};

void PrintTo(const BadCase& c, std::ostream* os) {
  *os << c.label;
}

class DeploymentRefused : public ::testing::TestWithParam<BadCase> {};

TEST_P(DeploymentRefused, NamesFileLineAndField) {
  const BadCase& c = GetParam();
  const DeploymentError e = refused(c.text);
  EXPECT_EQ(e.line(), c.line) << e.what();
  EXPECT_EQ(e.field(), c.field) << e.what();
  EXPECT_NE(std::string(e.what()).find(c.message_part), std::string::npos) << e.what();
  if (c.line > 0) {
    EXPECT_NE(std::string(e.what()).find("/srv/d/test.yaml:" + std::to_string(c.line) + ":"),
              std::string::npos)
        << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, DeploymentRefused,
    ::testing::Values(
        BadCase{"unknown_top_key", "name: x\nprocesess: []\n", 2, "procesess", "unknown key"},
        BadCase{"unknown_process_key", "processes:\n  - name: a\n    command: sleep\n    restrat: never\n", 4,
                "processes[0].restrat", "unknown key"},
        BadCase{"missing_command", "processes:\n  - name: a\n    args: [x]\n", 2, "processes[0] (a).command",
                "missing"},
        BadCase{"empty_command", "processes:\n  - name: a\n    command: \"\"\n", 3,
                "processes[0] (a).command", "empty"},
        BadCase{"command_not_found", "processes:\n  - name: a\n    command: missing-program\n", 3,
                "processes[0] (a).command", "not found"},
        BadCase{"path_not_executable", "processes:\n  - name: a\n    command: ./nothing\n", 3,
                "processes[0] (a).command", "not an executable"},
        BadCase{"bad_policy", "processes:\n  - name: a\n    command: sleep\n    restart: sometimes\n", 4,
                "processes[0] (a).restart", "unknown policy 'sometimes'"},
        BadCase{"bad_policy_in_map",
                "processes:\n  - name: a\n    command: sleep\n    restart:\n      policy: always\n", 5,
                "processes[0] (a).restart.policy", "unknown policy 'always'"},
        BadCase{"policy_missing",
                "processes:\n  - name: a\n    command: sleep\n    restart:\n      limit: 2\n", 5,
                "processes[0] (a).restart.policy", "missing"},
        BadCase{"negative_limit",
                "processes:\n  - name: a\n    command: sleep\n    restart:\n      policy: on-failure\n"
                "      limit: -1\n",
                6, "processes[0] (a).restart.limit", "whole number"},
        BadCase{"limit_with_never",
                "processes:\n  - name: a\n    command: sleep\n    restart: {policy: never, limit: 2}\n", 4,
                "processes[0] (a).restart.limit", "on-failure"},
        BadCase{"unknown_restart_key",
                "processes:\n  - name: a\n    command: sleep\n    restart: {policy: on-failure, tries: 2}\n",
                4, "processes[0] (a).restart.tries", "unknown key"},
        BadCase{"factor_below_one",
                "processes:\n  - name: a\n    command: sleep\n    restart: {policy: on-failure, "
                "backoff_factor: 0.5}\n",
                4, "processes[0] (a).restart.backoff_factor", "[1, 100]"},
        BadCase{"max_below_backoff",
                "processes:\n  - name: a\n    command: sleep\n"
                "    restart: {policy: on-failure, backoff_s: 5, backoff_max_s: 1}\n",
                4, "processes[0] (a).restart.backoff_max_s", "less than"},
        BadCase{"backoff_not_number",
                "processes:\n  - name: a\n    command: sleep\n    restart: {policy: on-failure, backoff_s: "
                "soon}\n",
                4, "processes[0] (a).restart.backoff_s", "expected a number"},
        BadCase{"domain_out_of_range", "domain: 300\nprocesses:\n  - name: a\n    command: sleep\n", 1,
                "domain", "[0, 232]"},
        BadCase{"process_domain_fraction", "processes:\n  - name: a\n    command: sleep\n    domain: 1.5\n",
                4, "processes[0] (a).domain", "whole number"},
        BadCase{"required_not_bool", "processes:\n  - name: a\n    command: sleep\n    required: maybe\n", 4,
                "processes[0] (a).required", "true or false"},
        BadCase{"duplicate_name",
                "processes:\n  - name: a\n    command: sleep\n  - name: a\n    command: sleep\n", 4,
                "processes[1].name", "duplicate"},
        BadCase{"bad_name", "processes:\n  - name: \"a b\"\n    command: sleep\n", 2, "processes[0].name",
                "not a name"},
        BadCase{"missing_name", "processes:\n  - command: sleep\n", 2, "processes[0].name", "missing"},
        BadCase{"no_processes", "name: x\n", 1, "processes", "missing"},
        BadCase{"empty_processes", "processes: []\n", 1, "processes", "non-empty"},
        BadCase{"processes_not_list", "processes: {a: 1}\n", 1, "processes", "non-empty list"},
        BadCase{"args_not_list", "processes:\n  - name: a\n    command: sleep\n    args: x\n", 4,
                "processes[0] (a).args", "list"},
        BadCase{"arg_not_scalar", "processes:\n  - name: a\n    command: sleep\n    args: [[1]]\n", 4,
                "processes[0] (a).args[0]", "string"},
        BadCase{"env_not_map", "processes:\n  - name: a\n    command: sleep\n    env: [A]\n", 4,
                "processes[0] (a).env", "mapping"},
        BadCase{"env_bad_name", "processes:\n  - name: a\n    command: sleep\n    env: {1A: x}\n", 4,
                "processes[0] (a).env", "not a valid variable name"},
        BadCase{"env_sets_domain", "env: {FZM_DOMAIN: \"3\"}\nprocesses:\n  - name: a\n    command: sleep\n",
                1, "env.FZM_DOMAIN", "domain:"},
        BadCase{"unset_variable", "processes:\n  - name: a\n    command: sleep\n    args: [\"${NOPE}\"]\n", 4,
                "processes[0] (a).args[0]", "NOPE is not set"},
        BadCase{"profile_unreadable", "profile: nowhere.xml\nprocesses:\n  - name: a\n    command: sleep\n",
                1, "profile", "cannot read profile"},
        BadCase{"grace_zero", "processes:\n  - name: a\n    command: sleep\n    stop_grace_s: 0\n", 4,
                "processes[0] (a).stop_grace_s", "seconds"},
        BadCase{
            "heartbeat_timeout_on_plain",
            "processes:\n  - name: a\n    command: sleep\n    service: false\n    heartbeat_timeout_s: 2\n",
            5, "processes[0] (a).heartbeat_timeout_s", "service"},
        BadCase{"working_dir_missing",
                "processes:\n  - name: a\n    command: sleep\n    working_dir: /nonexistent/dir\n", 4,
                "processes[0] (a).working_dir", "no such directory"},
        BadCase{"duplicate_key", "processes:\n  - name: a\n    command: sleep\n    command: true\n", 4,
                "processes[0].command", "duplicate key"},
        BadCase{
            "host_missing_in_hosted_file",
            "processes:\n  - name: a\n    host: h1\n    command: sleep\n  - name: b\n    command: sleep\n", 5,
            "processes[1] (b).host", "hosts (h1)"},
        BadCase{"host_bad_name", "processes:\n  - name: a\n    host: \"h 1\"\n    command: sleep\n", 3,
                "processes[0] (a).host", "not a name"},
        BadCase{"host_not_scalar", "processes:\n  - name: a\n    host: [h1]\n    command: sleep\n", 3,
                "processes[0] (a).host", "string"},
        BadCase{"host_at_top_level", "host: h1\nprocesses:\n  - name: a\n    command: sleep\n", 1, "host",
                "unknown key"},
        BadCase{"not_yaml", "processes: [\n  - name: a\n", 2, "", "not valid YAML"},
        BadCase{"top_not_map", "- a\n- b\n", 1, "", "mapping"}),
    [](const ::testing::TestParamInfo<BadCase>& p) { return std::string(p.param.label); });

TEST(DeploymentLoad, MissingFileIsRefusedWithItsName) {
  try {
    load_deployment("/nonexistent/dir/deploy.yaml", fake_options());
    FAIL() << "accepted a missing file";
  } catch (const DeploymentError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/dir/deploy.yaml");
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

// The files in deploy/ stay valid as the format evolves. Commands are taken
// as found (which binaries exist depends on what is built).
TEST(ShippedDeployments, EveryDeployYamlParses) {
  ParseOptions o;
  o.find_executable = [](const std::string& command) -> std::optional<std::string> {
    return "/bin/" + command;
  };
  o.is_executable = [](const std::string&) { return true; };
  // What a user exports on each host for deploy/office-multihost.yaml; the
  // rest from the environment (its ${NAME:-default}s take their defaults).
  o.getenv = [](const std::string& name) -> std::optional<std::string> {
    if (name == "FZM_DDS_ADDRESS") return std::string("10.0.0.2");
    if (name == "FZM_DISCOVERY_SERVER") return std::string("10.0.0.1");
    if (const char* value = std::getenv(name.c_str())) return std::string(value);
    return std::nullopt;
  };
  int files = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(FZM_SOURCE_DIR) / "deploy")) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    EXPECT_NO_THROW({
      const auto d = load_deployment(entry.path().string(), o);
      EXPECT_FALSE(d.processes.empty()) << entry.path();
      // A file that names hosts gives each host something to run.
      for (const auto& host : d.hosts) EXPECT_FALSE(select_host(d, host, "", false).processes.empty());
    }) << entry.path();
  }
  EXPECT_GE(files, 1);
}

// The system split over hosts: each host's part, the Discovery Servers as
// plain programs (no --profile; they send no heartbeat) on host a.
TEST(ShippedDeployments, OfficeMultihostSplitsTheSystemOverThreeHosts) {
  ParseOptions o;
  o.find_executable = [](const std::string& command) -> std::optional<std::string> {
    return "/bin/" + command;
  };
  o.is_executable = [](const std::string&) { return true; };
  o.getenv = [](const std::string& name) -> std::optional<std::string> {
    if (name == "FZM_DDS_ADDRESS") return std::string("10.0.0.2");
    if (name == "FZM_DISCOVERY_SERVER") return std::string("10.0.0.1");
    return std::nullopt;
  };
  const std::string file = std::string(FZM_SOURCE_DIR) + "/deploy/office-multihost.yaml";
  const auto d = load_deployment(file, o);
  EXPECT_EQ(d.hosts, (std::vector<std::string>{"a", "b", "c"}));
  const auto names = [&](const std::string& host) {
    std::vector<std::string> out;
    for (const auto& p : select_host(d, host, "", false).processes) out.push_back(p.name);
    return out;
  };
  EXPECT_EQ(names("a"), (std::vector<std::string>{"discovery", "discovery-backup", "sim"}));
  EXPECT_EQ(names("b"), (std::vector<std::string>{"planner", "navigator"}));
  EXPECT_EQ(names("c"), std::vector<std::string>{"logger"});
  const auto& ds = d.processes[0];
  EXPECT_FALSE(ds.service);
  EXPECT_EQ(ds.argv(), (std::vector<std::string>{"/bin/fastdds", "discovery", "-i", "0", "-l", "10.0.0.1",
                                                 "-p", "11811"}));
  EXPECT_EQ(ds.restart.kind, RestartKind::kOnFailure);
  EXPECT_EQ(d.processes[1].argv(), (std::vector<std::string>{"/bin/fastdds", "discovery", "-i", "1", "-l",
                                                             "10.0.0.1", "-p", "11812"}));
  for (const auto& p : d.processes) {
    EXPECT_EQ(std::filesystem::path(p.profile).filename(), "discovery-client.xml") << p.name;
    EXPECT_EQ(p.environment().at("FZM_DDS_ADDRESS"), "10.0.0.2") << p.name;
    EXPECT_EQ(p.environment().at("FZM_DISCOVERY_SERVER"), "10.0.0.1") << p.name;
    if (p.service) {
      EXPECT_EQ(p.argv()[1], "--profile") << p.name;
    }
  }
  // Without the addresses the file is refused before anything starts.
  o.getenv = [](const std::string&) -> std::optional<std::string> { return std::nullopt; };
  EXPECT_THROW(load_deployment(file, o), DeploymentError);
}

// Issue 15: `stop_grace_s: .nan` passed the "(0, 86400]" check (the plan
// printed -9223372036854775808 ms and the process was SIGKILLed at once);
// backoff_s, backoff_max_s, heartbeat_timeout_s and backoff_factor the same.
// Every non-finite number is refused at its line, naming the field.
TEST(DeploymentParse, NonFiniteNumbersAreRefusedAtTheirLine) {
  struct Case {
    std::string text;
    int line;
    std::string field;
  };
  const std::string head = "processes:\n  - name: nav\n    command: fzm-navigator\n";
  const std::vector<Case> cases = {
      {"stop_grace_s: .nan\n" + head, 1, "stop_grace_s"},
      {head + "    stop_grace_s: .nan\n", 4, "processes[0] (nav).stop_grace_s"},
      {head + "    stop_grace_s: .inf\n", 4, "processes[0] (nav).stop_grace_s"},
      {head + "    heartbeat_timeout_s: .NaN\n", 4, "processes[0] (nav).heartbeat_timeout_s"},
      {head + "    restart: {policy: on-failure, backoff_s: .nan}\n", 4,
       "processes[0] (nav).restart.backoff_s"},
      {head + "    restart: {policy: on-failure, backoff_max_s: .nan}\n", 4,
       "processes[0] (nav).restart.backoff_max_s"},
      {head + "    restart: {policy: on-failure, backoff_factor: .nan}\n", 4,
       "processes[0] (nav).restart.backoff_factor"},
      {head + "    restart: {policy: on-failure, limit: .nan}\n", 4, "processes[0] (nav).restart.limit"},
      {"domain: .nan\n" + head, 1, "domain"},
  };
  for (const auto& c : cases) {
    const DeploymentError e = refused(c.text);
    EXPECT_EQ(e.line(), c.line) << c.text;
    EXPECT_EQ(e.field(), c.field) << c.text;
    EXPECT_NE(e.problem().find("finite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fzm::launcher
