#pragma once
// Who can talk to whom on a domain, from discovery data alone: every
// participant's writers and readers with the QoS they announce, and, for
// each, the endpoints of the other kind on its topic that it matches or the
// reasons it does not (the DDS request-vs-offered rules, the type name, the
// data representation). No Fast DDS here: fzm/dds/discovery.hpp fills it
// from the middleware's discovery callbacks; `fzm status --endpoints` and
// `fzm launch` print it (docs/conformance.md, "What does not connect").
//
// It is the truth a plugged-in component needs and DDS keeps silent about:
// a reader whose writer asks for a shorter deadline, a topic whose type name
// differs by one letter, an XCDR2 writer a Fast DDS 2.9 reader cannot read
// simply never match, and nothing is delivered.

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "fzm/dds/events.hpp"

namespace fzm::dds {

enum class EndpointKind { kWriter, kReader };

// The data representations of DDS-XTypes (values as on the wire).
enum class Representation : std::int16_t { kXcdr1 = 0, kXml = 1, kXcdr2 = 2 };

// The QoS policies that decide a match, as announced in discovery.
struct AnnouncedQos {
  bool reliable = false;
  int durability = 0;  // 0 volatile, 1 transient local, 2 transient, 3 persistent
  std::optional<std::chrono::nanoseconds> deadline;  // nullopt: infinite
  int liveliness = 0;                                // 0 automatic, 1 manual by participant, 2 by topic
  std::optional<std::chrono::nanoseconds> liveliness_lease;  // nullopt: infinite
  bool exclusive_ownership = false;
  // A writer uses its first; a reader accepts any. Empty: XCDR1 only, the
  // default of DDS-XTypes 1.3 §7.6.3.1.1.
  std::vector<Representation> representations;
};

struct Endpoint {
  Guid guid{};
  EndpointKind kind = EndpointKind::kWriter;
  std::string topic;
  std::string type;
  AnnouncedQos qos;
};

struct ParticipantInfo {
  GuidPrefix prefix{};
  std::string name;        // the participant's name (the project's: the program's)
  std::optional<int> pid;  // the project's participants announce it (property "fzm.pid")
};

// Why `writer` and `reader`, on the same topic name, do not match: one
// sentence per policy, from the reader's side ("deadline: requested 0.1 s,
// offered 2 s"); empty when they match.
std::vector<std::string> match_problems(const Endpoint& writer, const Endpoint& reader);

// What the project's contract says about an endpoint's topic: nothing when
// it agrees, else "not a topic of the contract" or the type it expects.
std::optional<std::string> contract_problem(const Endpoint& endpoint);

// A peer endpoint on the same topic, and whether the two match.
struct PeerLink {
  std::string participant;  // its participant's name (or GUID prefix)
  std::optional<int> pid;
  bool matches = false;
  std::vector<std::string> problems;  // when not
};

struct EndpointView {
  Endpoint endpoint;
  std::vector<PeerLink> peers;  // the endpoints of the other kind on its topic
  std::optional<std::string> contract_problem;
  std::size_t matched() const;
  // A peer exists but none matches, or the contract disagrees: something a
  // user must fix (an endpoint with no peer at all may simply be unused).
  bool broken() const;
};

struct ParticipantView {
  ParticipantInfo info;
  std::vector<EndpointView> endpoints;  // by topic, writers first
};

// The discovered domain. Updated from middleware threads; thread-safe.
class EndpointGraph {
 public:
  void participant_seen(const ParticipantInfo& participant);
  // Forgets the participant and its endpoints.
  void participant_gone(const GuidPrefix& prefix);
  void endpoint_seen(const Endpoint& endpoint);
  void endpoint_gone(const Guid& guid);
  // One participant (say, the one asking) left out of every view.
  void ignore(const GuidPrefix& prefix);

  // Every participant but the ignored, by name then prefix, with its
  // endpoints and their links. Endpoints whose participant is not (yet)
  // known are listed under their GUID prefix.
  std::vector<ParticipantView> snapshot() const;

 private:
  mutable std::mutex mutex_;
  std::vector<ParticipantInfo> participants_;
  std::vector<Endpoint> endpoints_;
  std::vector<GuidPrefix> ignored_;
};

// "01.0f.2a.…": a GUID prefix as text.
std::string to_string(const GuidPrefix& prefix);

// The views as text: one block per participant, one line per endpoint with
// whom it matches, each broken link's reasons below it. `only_broken`
// leaves out the endpoints that are fine; `names` (process id -> a name of
// the caller's, such as a deployment's) is shown beside the participant's.
void print_endpoints(std::ostream& out, const std::vector<ParticipantView>& views, bool only_broken = false,
                     const std::map<int, std::string>& names = {});

}  // namespace fzm::dds
