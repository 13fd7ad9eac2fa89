#include "fzm/dds/endpoint_graph.hpp"

#include <algorithm>
#include <cstdio>
#include <tuple>

#include <spdlog/fmt/fmt.h>

#include "fzm/contract/topics.hpp"

namespace fzm::dds {
namespace {

std::string seconds(const std::optional<std::chrono::nanoseconds>& d) {
  if (!d) return "infinite";
  return fmt::format("{:g} s", std::chrono::duration<double>(*d).count());
}

// Shorter is stricter; nullopt is infinite.
bool longer(const std::optional<std::chrono::nanoseconds>& a,
            const std::optional<std::chrono::nanoseconds>& b) {
  if (!b) return false;
  return !a || *a > *b;
}

const char* durability_name(int kind) {
  switch (kind) {
    case 0:
      return "volatile";
    case 1:
      return "transient local";
    case 2:
      return "transient";
    default:
      return "persistent";
  }
}

const char* liveliness_name(int kind) {
  switch (kind) {
    case 0:
      return "automatic";
    case 1:
      return "manual by participant";
    default:
      return "manual by topic";
  }
}

const char* representation_name(Representation r) {
  switch (r) {
    case Representation::kXcdr1:
      return "XCDR1";
    case Representation::kXml:
      return "XML";
    case Representation::kXcdr2:
      return "XCDR2";
  }
  return "?";
}

GuidPrefix prefix_of(const Guid& guid) {
  GuidPrefix p{};
  std::copy_n(guid.begin(), p.size(), p.begin());
  return p;
}

}  // namespace

std::vector<std::string> match_problems(const Endpoint& writer, const Endpoint& reader) {
  std::vector<std::string> problems;
  const auto& w = writer.qos;
  const auto& r = reader.qos;
  if (writer.type != reader.type)
    problems.push_back(fmt::format("type: the writer's is {}, the reader's {}", writer.type, reader.type));
  if (r.reliable && !w.reliable)
    problems.emplace_back("reliability: requested reliable, offered best effort");
  if (w.durability < r.durability)
    problems.push_back(fmt::format("durability: requested {}, offered {}", durability_name(r.durability),
                                   durability_name(w.durability)));
  if (longer(w.deadline, r.deadline))
    problems.push_back(
        fmt::format("deadline: requested {}, offered {}", seconds(r.deadline), seconds(w.deadline)));
  if (w.liveliness < r.liveliness)
    problems.push_back(fmt::format("liveliness: requested {}, offered {}", liveliness_name(r.liveliness),
                                   liveliness_name(w.liveliness)));
  if (longer(w.liveliness_lease, r.liveliness_lease))
    problems.push_back(fmt::format("liveliness lease: requested {}, offered {}", seconds(r.liveliness_lease),
                                   seconds(w.liveliness_lease)));
  if (w.exclusive_ownership != r.exclusive_ownership)
    problems.push_back(fmt::format("ownership: the writer's is {}, the reader's {}",
                                   w.exclusive_ownership ? "exclusive" : "shared",
                                   r.exclusive_ownership ? "exclusive" : "shared"));
  const Representation used = w.representations.empty() ? Representation::kXcdr1 : w.representations.front();
  const bool accepted =
      r.representations.empty()
          ? used == Representation::kXcdr1
          : std::find(r.representations.begin(), r.representations.end(), used) != r.representations.end();
  if (!accepted) {
    std::string reads;
    if (r.representations.empty()) reads = "XCDR1";
    for (const auto rep : r.representations)
      reads += (reads.empty() ? "" : ", ") + std::string(representation_name(rep));
    problems.push_back(
        fmt::format("data representation: the writer writes {}, the reader reads {} (the "
                    "project's types are @final, XCDR1: docs/conformance.md)",
                    representation_name(used), reads));
  }
  return problems;
}

std::optional<std::string> contract_problem(const Endpoint& endpoint) {
  // Only the project's namespace is the contract's; other topics may be a
  // user's own.
  if (endpoint.topic.rfind("fzm/", 0) != 0) return std::nullopt;
  for (const auto* spec : contract::topics::kAll) {
    if (spec->name != endpoint.topic) continue;
    if (spec->type_name != endpoint.type)
      return fmt::format("the contract's type for {} is {}, this endpoint's {}", endpoint.topic,
                         spec->type_name, endpoint.type);
    return std::nullopt;
  }
  return fmt::format("{} is not a topic of the contract (fzm contracts lists them)", endpoint.topic);
}

std::size_t EndpointView::matched() const {
  return static_cast<std::size_t>(
      std::count_if(peers.begin(), peers.end(), [](const PeerLink& p) { return p.matches; }));
}

bool EndpointView::broken() const {
  return contract_problem.has_value() || (!peers.empty() && matched() == 0);
}

void EndpointGraph::participant_seen(const ParticipantInfo& participant) {
  std::lock_guard lock(mutex_);
  for (auto& p : participants_) {
    if (p.prefix == participant.prefix) {
      p = participant;
      return;
    }
  }
  participants_.push_back(participant);
}

void EndpointGraph::participant_gone(const GuidPrefix& prefix) {
  std::lock_guard lock(mutex_);
  std::erase_if(participants_, [&](const ParticipantInfo& p) { return p.prefix == prefix; });
  std::erase_if(endpoints_, [&](const Endpoint& e) { return prefix_of(e.guid) == prefix; });
}

void EndpointGraph::endpoint_seen(const Endpoint& endpoint) {
  std::lock_guard lock(mutex_);
  for (auto& e : endpoints_) {
    if (e.guid == endpoint.guid) {
      e = endpoint;  // its QoS changed
      return;
    }
  }
  endpoints_.push_back(endpoint);
}

void EndpointGraph::endpoint_gone(const Guid& guid) {
  std::lock_guard lock(mutex_);
  std::erase_if(endpoints_, [&](const Endpoint& e) { return e.guid == guid; });
}

void EndpointGraph::ignore(const GuidPrefix& prefix) {
  std::lock_guard lock(mutex_);
  ignored_.push_back(prefix);
}

std::vector<ParticipantView> EndpointGraph::snapshot() const {
  std::lock_guard lock(mutex_);
  const auto ignored = [this](const GuidPrefix& p) {
    return std::find(ignored_.begin(), ignored_.end(), p) != ignored_.end();
  };
  const auto participant_of = [this](const GuidPrefix& p) -> ParticipantInfo {
    for (const auto& info : participants_)
      if (info.prefix == p) return info;
    return ParticipantInfo{p, to_string(p), std::nullopt};
  };
  std::vector<ParticipantView> views;
  const auto view_of = [&views](const ParticipantInfo& info) -> ParticipantView& {
    for (auto& v : views)
      if (v.info.prefix == info.prefix) return v;
    views.push_back(ParticipantView{info, {}});
    return views.back();
  };
  for (const auto& info : participants_)
    if (!ignored(info.prefix)) view_of(info);
  for (const auto& e : endpoints_) {
    const GuidPrefix owner = prefix_of(e.guid);
    if (ignored(owner)) continue;
    EndpointView ev{e, {}, contract_problem(e)};
    for (const auto& other : endpoints_) {
      if (other.kind == e.kind || other.topic != e.topic || ignored(prefix_of(other.guid))) continue;
      const auto peer = participant_of(prefix_of(other.guid));
      PeerLink link{peer.name, peer.pid, false, {}};
      link.problems = e.kind == EndpointKind::kWriter ? match_problems(e, other) : match_problems(other, e);
      link.matches = link.problems.empty();
      ev.peers.push_back(std::move(link));
    }
    view_of(participant_of(owner)).endpoints.push_back(std::move(ev));
  }
  for (auto& v : views) {
    std::sort(v.endpoints.begin(), v.endpoints.end(), [](const EndpointView& a, const EndpointView& b) {
      return std::tie(a.endpoint.topic, a.endpoint.kind) < std::tie(b.endpoint.topic, b.endpoint.kind);
    });
  }
  std::sort(views.begin(), views.end(), [](const ParticipantView& a, const ParticipantView& b) {
    return std::tie(a.info.name, a.info.prefix) < std::tie(b.info.name, b.info.prefix);
  });
  return views;
}

std::string to_string(const GuidPrefix& prefix) {
  std::string s;
  for (std::size_t i = 0; i < prefix.size(); ++i) s += fmt::format("{}{:02x}", i == 0 ? "" : ".", prefix[i]);
  return s;
}

void print_endpoints(std::ostream& out, const std::vector<ParticipantView>& views, bool only_broken,
                     const std::map<int, std::string>& names) {
  const auto who = [&names](const std::string& name, const std::optional<int>& pid) {
    if (!pid) return name;
    if (const auto it = names.find(*pid); it != names.end() && it->second != name)
      return fmt::format("{} = {} (pid {})", it->second, name, *pid);
    return fmt::format("{} (pid {})", name, *pid);
  };
  for (const auto& v : views) {
    const auto broken = std::count_if(v.endpoints.begin(), v.endpoints.end(),
                                      [](const EndpointView& e) { return e.broken(); });
    if (only_broken && broken == 0) continue;
    out << who(v.info.name, v.info.pid) << ": " << v.endpoints.size() << " endpoint(s)";
    if (broken > 0) out << ", " << broken << " that cannot connect";
    out << "\n";
    for (const auto& e : v.endpoints) {
      if (only_broken && !e.broken()) continue;
      const bool writer = e.endpoint.kind == EndpointKind::kWriter;
      out << "  " << (writer ? "writer " : "reader ") << e.endpoint.topic << " [" << e.endpoint.type << "]: ";
      if (e.peers.empty()) {
        out << "no " << (writer ? "reader" : "writer") << " on the domain";
      } else {
        std::string matched;
        for (const auto& p : e.peers)
          if (p.matches) matched += (matched.empty() ? "" : ", ") + who(p.participant, p.pid);
        out << (matched.empty() ? "matches NO " + std::string(writer ? "reader" : "writer")
                                : "matches " + matched);
      }
      out << "\n";
      if (e.contract_problem) out << "    contract: " << *e.contract_problem << "\n";
      for (const auto& p : e.peers) {
        if (p.matches) continue;
        out << "    not " << who(p.participant, p.pid) << "'s " << (writer ? "reader" : "writer") << ": ";
        for (std::size_t i = 0; i < p.problems.size(); ++i) out << (i == 0 ? "" : "; ") << p.problems[i];
        out << "\n";
      }
    }
  }
}

}  // namespace fzm::dds
