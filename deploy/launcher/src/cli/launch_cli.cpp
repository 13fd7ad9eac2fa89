#include "fzm/launcher/launch_cli.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "fzm/app/heartbeat.hpp"
#include "fzm/dds/domain.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/launcher/deployment.hpp"
#include "fzm/launcher/runtime.hpp"
#include "fzm/launcher/status_table.hpp"
#include "heartbeat_watch.hpp"

namespace fzm::launcher {
namespace {

static_assert(kMaxDomainId == dds::kMaxDomainId,
              "fzm_launcher and fzm_dds disagree on the largest domain id");

// One participant per (domain, profile) the deployment's services use, each
// with a heartbeat watch feeding the poll loop's queue.
struct Watch {
  std::unique_ptr<dds::EndpointGraph> graph;  // what its participant discovers
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<HeartbeatWatch> watch;
};

}  // namespace

int launch(const LaunchOptions& options, std::ostream& out, std::ostream& err) {
  ParseOptions parse;
  Deployment deployment;
  try {
    parse.default_domain = dds::resolve_domain_id(options.domain);
    const char* fzm_host = std::getenv("FZM_HOST");
    deployment = select_host(load_deployment(options.file, parse), options.host,
                             fzm_host == nullptr ? std::string() : std::string(fzm_host), options.check);
  } catch (const std::invalid_argument& e) {  // bad --domain or $FZM_DOMAIN
    err << "fzm launch: " << e.what() << '\n';
    return kExitBadDeployment;
  } catch (const DeploymentError& e) {
    err << "fzm launch: " << e.what() << "\nfzm launch: nothing started\n";
    return kExitBadDeployment;
  }
  if (options.check) {
    out << describe_deployment(deployment);
    return kExitOk;
  }

  try {
    // Before any thread: DDS threads must inherit the blocked mask.
    SignalFd signals(launcher_signals());
    HeartbeatQueue queue;
    std::map<std::pair<int, std::string>, Watch> watches;
    std::unique_ptr<app::HeartbeatPublisher> own;
    if (options.heartbeats) {
      std::vector<std::pair<int, std::string>> keys{{parse.default_domain, std::string()}};
      for (const auto& p : deployment.processes) {
        if (p.service) keys.emplace_back(p.domain, p.profile);
      }
      for (const auto& key : keys) {
        if (watches.contains(key)) continue;
        Watch w;
        w.graph = std::make_unique<dds::EndpointGraph>();
        w.participant =
            std::make_unique<dds::Participant>(dds::ParticipantOptions{.domain_id = key.first,
                                                                       .name = "fzm-launch",
                                                                       .profile_file = key.second,
                                                                       .profile_name = {},
                                                                       .discovery = w.graph.get()});
        w.watch = std::make_unique<HeartbeatWatch>(
            *w.participant, [&queue](const HeartbeatQueue::Event& e) { queue.push(e); });
        watches.emplace(key, std::move(w));
      }
      // The launcher's own heartbeat goes where its first service's do (on
      // another host, fzm status with that profile hears it); with no
      // service, on the default participant.
      auto& first = watches.at(keys.size() > 1 ? keys[1] : keys.front());
      own = std::make_unique<app::HeartbeatPublisher>(*first.participant, "fzm-launch");
      own->set_state(msg::SERVICE_RUNNING, "deployment " + deployment.name + " (" + deployment.file + ")" +
                                               (deployment.host.empty() ? "" : " host " + deployment.host));
    }
    err << "[fzm launch] " << deployment.name << ": " << deployment.processes.size() << " process"
        << (deployment.processes.size() == 1 ? "" : "es")
        << (deployment.host.empty() ? "" : " on host " + deployment.host) << " from " << deployment.file
        << " (launcher pid " << ::getpid() << ")\n"
        << std::flush;
    RuntimeOptions runtime{&out, &err, options.heartbeats ? &queue : nullptr};
    if (options.heartbeats) {
      runtime.endpoints = [&watches](bool all, const std::map<int, std::string>& names) {
        std::ostringstream text;
        for (const auto& [key, w] : watches) {
          if (watches.size() > 1)
            text << "domain " << key.first << (key.second.empty() ? "" : " " + key.second) << ":\n";
          dds::print_endpoints(text, w.graph->snapshot(), !all, names);
        }
        return text.str();
      };
    }
    const int code = run_deployment(deployment, signals, runtime);
    if (own) own->set_state(msg::SERVICE_STOPPING);
    err << "[fzm launch] " << deployment.name << ": done, exit code " << code << '\n' << std::flush;
    return code;
  } catch (const std::exception& e) {
    err << "[fzm launch] internal error: " << e.what() << '\n';
    return kExitInternal;
  }
}

int status(const StatusOptions& options, std::ostream& out, std::ostream& err) {
  if (!(options.duration_s > 0.0 && options.duration_s <= 3600.0)) {
    err << "fzm status: --duration must be in (0, 3600] seconds\n";
    return 2;
  }
  int domain = 0;
  try {
    domain = dds::resolve_domain_id(options.domain);
  } catch (const std::invalid_argument& e) {
    err << "fzm status: " << e.what() << '\n';
    return 2;
  }
  std::mutex mutex;  // guards seen
  std::map<std::pair<std::string, pid_t>, HeartbeatSeen> seen;
  dds::EndpointGraph graph;
  // Under a Discovery Server a CLIENT hears only of the endpoints on its
  // own topics; the whole graph needs a SUPER_CLIENT. The shipped
  // discovery-client.xml takes its role from FZM_DISCOVERY_ROLE, so ask
  // for it unless the user chose (docs/deploy.md, "Which discovery").
  if (options.endpoints) ::setenv("FZM_DISCOVERY_ROLE", "SUPER_CLIENT", 0);
  try {
    dds::Participant participant({.domain_id = domain,
                                  .name = "fzm-status",
                                  .profile_file = options.profile,
                                  .profile_name = {},
                                  .discovery = &graph});
    HeartbeatWatch watch(participant, [&](const HeartbeatQueue::Event& e) {
      std::lock_guard lock(mutex);
      if (e.lost) {
        for (auto& [key, h] : seen) {
          if (key.second == e.sample.pid) h.lost = true;
        }
        return;
      }
      auto& h = seen[{e.sample.name, e.sample.pid}];
      h.sample = e.sample;
      h.received = Clock::now();
      h.lost = false;
    });
    std::this_thread::sleep_for(std::chrono::duration<double>(options.duration_s));
  } catch (const std::exception& e) {
    err << "fzm status: " << e.what() << '\n';
    return 4;
  }
  std::vector<HeartbeatSeen> rows;
  for (auto& [key, h] : seen) rows.push_back(h);
  if (!options.endpoints) {
    if (rows.empty()) {
      err << "fzm status: no heartbeat heard on domain " << domain << " in " << options.duration_s << " s\n";
      return 1;
    }
    out << heartbeat_table(std::move(rows), Clock::now());
    return 0;
  }
  // The endpoints: every participant discovered, a replacement on another
  // DDS implementation included, heartbeat or not.
  const auto views = graph.snapshot();
  if (views.empty()) {
    err << "fzm status: no participant discovered on domain " << domain << " in " << options.duration_s
        << " s\n";
    return 1;
  }
  if (!rows.empty()) out << heartbeat_table(std::move(rows), Clock::now());
  std::map<int, std::string> names;
  for (const auto& [key, h] : seen) names[static_cast<int>(key.second)] = key.first;
  out << "== endpoints on domain " << domain << " ==\n";
  dds::print_endpoints(out, views, options.problems_only, names);
  const bool broken = std::any_of(views.begin(), views.end(), [](const dds::ParticipantView& v) {
    return std::any_of(v.endpoints.begin(), v.endpoints.end(),
                       [](const dds::EndpointView& e) { return e.broken(); });
  });
  if (broken) err << "fzm status: some endpoints cannot connect (the reasons are above each)\n";
  return broken ? 3 : 0;
}

void add_launch_commands(CLI::App& root, fzm::app::CliContext& context) {
  auto launch_opts = std::make_shared<LaunchOptions>();
  CLI::App* l = root.add_subcommand("launch", "Start the processes of a deployment file and supervise them");
  l->add_option("file", launch_opts->file, "deployment file (deploy/*.yaml; format in docs/launch.md)")
      ->required();
  l->add_option("--domain", launch_opts->domain,
                "DDS domain of processes and files that name none (default: $FZM_DOMAIN, else 0)");
  l->add_flag("--check", launch_opts->check, "check the file and print what would be started, start nothing");
  l->add_option("--host", launch_opts->host,
                "start only the processes with this 'host:' (default: $FZM_HOST); required for a file that "
                "names hosts, except with --check (then the whole plan is shown)");
  l->add_flag_callback(
      "--no-heartbeats", [launch_opts] { launch_opts->heartbeats = false; },
      "do not use DDS: no heartbeat watch, no launcher heartbeat");
  l->footer(
      "Exit codes: 0 stopped on request or all ended successfully; 1 a required process failed; "
      "2 bad deployment file, domain or host, nothing started; 3 an optional process failed for good; "
      "4 internal error.\nSIGUSR1 prints the status table; SIGINT/SIGTERM stop all (twice: kill at once).");
  l->callback([launch_opts, &context] { context.exit_code = launch(*launch_opts, std::cout, std::cerr); });

  auto status_opts = std::make_shared<StatusOptions>();
  CLI::App* s = root.add_subcommand("status", "Listen to heartbeats for a while and print who is alive");
  s->add_option("--domain", status_opts->domain, "DDS domain id (default: $FZM_DOMAIN, else 0)");
  s->add_option("--profile", status_opts->profile,
                "Fast DDS XML profile instead of the built-in loopback transport")
      ->check(CLI::ExistingFile);
  s->add_option("--duration", status_opts->duration_s, "seconds to listen")->capture_default_str();
  s->add_flag("--endpoints", status_opts->endpoints,
              "also show every participant's writers and readers, whom each matches, and why not (QoS, type "
              "name, data representation, a topic not in the contract)");
  s->add_flag("--problems", status_opts->problems_only,
              "with --endpoints: only the endpoints that cannot connect");
  s->footer(
      "Exit codes: 0 heard; 1 nothing heard (no heartbeat; with --endpoints: no participant); 2 bad options; "
      "3 "
      "with --endpoints: an endpoint cannot connect to a peer on its topic; 4 DDS failed.");
  s->callback([status_opts, &context] { context.exit_code = status(*status_opts, std::cout, std::cerr); });
}

}  // namespace fzm::launcher
