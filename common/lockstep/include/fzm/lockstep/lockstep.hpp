#pragma once
/// @file
/// The participant's side of the lockstep protocol (docs/sim.md, "Lockstep
/// protocol"), as plain data without DDS so every service and test double
/// shares one implementation and it is tested alone:
///
/// - an `OutputLedger` stamps what a participant writes (its Origin: writer,
///   step, seq per topic and key) and says what it has written (its marks,
///   sent in its StepAck);
/// - a `Manifest` is what fzm/sim/clock says step k may use: for every
///   (writer, topic, key) the newest seq written before step k began;
/// - a `HeldInputs` keeps every sample a participant has received until the
///   step whose manifest covers it, then hands them over in one canonical
///   order (producing step, topic, writer, key, seq), so an answer to step k
///   depends on what was written up to step k and never on the order or the
///   moment DDS delivered it;
/// - an `AwaitedStreams` waits, boundedly, for a stream no manifest names.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

namespace fzm::lockstep {

/// Where a sample came from (idl: fzm::msg::LockstepOrigin).
struct Origin {
  std::string writer;      ///< participant name; "" = not a participant
  std::uint64_t step = 0;  ///< the step whose inputs produced it
  std::uint64_t seq = 0;   ///< 1, 2, ... per writer, topic and key; 0 = unstamped
};

/// One writer's newest sample on one topic and key (idl: fzm::msg::OutputMark).
struct Mark {
  std::string writer;
  std::string topic;
  std::string key;
  std::uint64_t seq = 0;
  friend bool operator==(const Mark&, const Mark&) = default;
};

/// The writer name fzm-sim stamps its own samples with.
inline constexpr std::string_view kSimulator = "sim";

/// What one participant has written: stamps each sample, remembers the newest
/// seq per (topic, key).
class OutputLedger {
 public:
  explicit OutputLedger(std::string writer) : writer_(std::move(writer)) {}
  const std::string& writer() const { return writer_; }
  /// The Origin of the next sample on (topic, key), written answering `step`.
  Origin stamp(std::string_view topic, std::string_view key, std::uint64_t step);
  /// Every (topic, key) written so far with its newest seq, in (topic, key) order.
  std::vector<Mark> marks() const;

 private:
  std::string writer_;
  std::map<std::pair<std::string, std::string>, std::uint64_t> newest_;
};

/// Newest seq per (writer, topic, key), and the participants of the run.
class Manifest {
 public:
  Manifest() = default;
  Manifest(std::vector<std::string> participants, const std::vector<Mark>& marks);

  /// Raises (never lowers) the newest seq of each mark's (writer, topic, key).
  void merge(const std::vector<Mark>& marks);
  /// The newest seq of (writer, topic, key) this manifest names; nullopt: none.
  std::optional<std::uint64_t> seq(std::string_view writer, std::string_view topic,
                                   std::string_view key) const;
  /// A sample from `writer` is held until a manifest covers it: `writer` is a
  /// participant of the run, or fzm-sim. Other writers' samples count on
  /// arrival, and so does everything while the manifest is inactive.
  bool gated(std::string_view writer) const;
  /// It names participants or marks: the clock came from a driver that
  /// speaks the protocol (a real-time clock or an older driver sends none).
  bool active() const { return gate_all_ || !participants_.empty() || !newest_.empty(); }
  /// Before the first clock: every stamped sample waits (which step it
  /// belongs to is not known yet); unstamped ones count on arrival.
  static Manifest before_first_clock() {
    Manifest m;
    m.gate_all_ = true;
    return m;
  }
  const std::vector<std::string>& participants() const { return participants_; }
  std::vector<Mark> marks() const;  // (writer, topic, key) order
  bool empty() const { return newest_.empty(); }

 private:
  std::vector<std::string> participants_;
  // (writer, topic, key) in that order, looked up by string_views without a
  // copy. Spelt out, not std::less<>: clang 14 cannot compare a tuple of
  // strings with a tuple of string_views through libstdc++ 12's operator<=>.
  struct MarkLess {
    using is_transparent = void;
    template <class A, class B>
    bool operator()(const A& a, const B& b) const {
      return std::tuple<std::string_view, std::string_view, std::string_view>(std::get<0>(a), std::get<1>(a),
                                                                              std::get<2>(a)) <
             std::tuple<std::string_view, std::string_view, std::string_view>(std::get<0>(b), std::get<1>(b),
                                                                              std::get<2>(b));
    }
  };
  std::map<std::tuple<std::string, std::string, std::string>, std::uint64_t, MarkLess> newest_;
  bool gate_all_ = false;
};

/// How long a step may stay incomplete (wall clock) before a participant
/// says what it still lacks (docs/sim.md, "Lockstep protocol", item 8).
inline constexpr std::chrono::seconds kReportMissingAfter{2};

/// The missing marks as a participant logs them, comma-separated:
/// "TOPIC from WRITER (key 'K', seq N; this reader matches M writer(s))",
/// M = `matched(topic)`, the writers its reader of that topic matches (0:
/// the two processes never matched).
std::string describe_missing(const std::vector<Mark>& missing,
                             const std::function<std::size_t(std::string_view topic)>& matched);

/// Which samples a participant reads: by topic, and optionally by key.
using Interest = std::function<bool(std::string_view topic, std::string_view key)>;

/// What a participant has received and not yet used, of any event type.
template <class Event>
class HeldInputs {
 public:
  /// `topic_rank` orders topics within one producing step (the catalogue's
  /// order); unknown topics go last. `newest_only` names the topics whose
  /// history keeps one sample per key (KEEP_LAST 1): DDS may replace an
  /// older sample of a writer's key by a newer one before a reader sees it,
  /// so of each (writer, topic, key) a release hands over only the newest —
  /// which every reader is sure to get — and the answer cannot depend on
  /// whether the older one happened to arrive.
  explicit HeldInputs(std::function<int(std::string_view topic)> topic_rank,
                      std::function<bool(std::string_view topic)> newest_only = {})
      : rank_(std::move(topic_rank)), newest_only_(std::move(newest_only)) {}

  /// Keeps a sample. One writer's samples arrive in the order written
  /// (reliable DDS), so a seq not above the newest received is a repeat — a
  /// writer sending a step's sample again — and is dropped; seq 0
  /// (unstamped) is always kept.
  void push(Event event, std::string_view topic, std::string_view key, const Origin& origin) {
    auto& newest = received_[{origin.writer, std::string(topic), std::string(key)}];
    if (origin.seq != 0 && origin.seq <= newest) return;
    newest = std::max(newest, origin.seq);
    held_.push_back(Held{std::move(event), std::string(topic), std::string(key), origin, arrival_++});
  }

  /// The marks of `manifest` that `interest` reads and that have not all
  /// arrived: while any is missing, step k's inputs are incomplete.
  std::vector<Mark> missing(const Manifest& manifest, const Interest& interest) const {
    std::vector<Mark> out;
    for (const Mark& m : manifest.marks()) {
      if (interest && !interest(m.topic, m.key)) continue;
      const auto it = received_.find({m.writer, m.topic, m.key});
      if (it == received_.end() || it->second < m.seq) out.push_back(m);
    }
    return out;
  }

  /// Hands over, in canonical order, every held sample `manifest` covers and
  /// every sample from a writer it does not gate (in arrival order, after
  /// the others); keeps the samples written after step k began.
  std::vector<Event> release(const Manifest& manifest) {
    std::vector<Held> now;
    std::vector<Held> later;
    for (Held& h : held_) {
      bool covered = !manifest.gated(h.origin.writer) || h.origin.seq == 0;
      if (!covered) {
        const auto s = manifest.seq(h.origin.writer, h.topic, h.key);
        covered = s && h.origin.seq <= *s;
      }
      (covered ? now : later).push_back(std::move(h));
    }
    held_ = std::move(later);
    std::stable_sort(now.begin(), now.end(), [this, &manifest](const Held& a, const Held& b) {
      return order(a, manifest) < order(b, manifest);
    });
    // Stamped samples of a keep-last-1 topic: the newest of each (writer, key) only.
    std::map<std::tuple<std::string_view, std::string_view, std::string_view>, std::uint64_t> newest;
    if (newest_only_) {
      for (const Held& h : now)
        if (h.origin.seq != 0 && newest_only_(h.topic)) {
          auto& seq = newest[{h.origin.writer, h.topic, h.key}];
          seq = std::max(seq, h.origin.seq);
        }
    }
    std::vector<Event> out;
    out.reserve(now.size());
    for (Held& h : now) {
      const auto it = newest.find({h.origin.writer, h.topic, h.key});
      if (it != newest.end() && h.origin.seq != 0 && h.origin.seq < it->second) continue;
      out.push_back(std::move(h.event));
    }
    return out;
  }

  /// Hands over everything held, in arrival order (real time: nothing waits).
  std::vector<Event> release_all() {
    std::vector<Event> out;
    out.reserve(held_.size());
    for (Held& h : held_) out.push_back(std::move(h.event));
    held_.clear();
    return out;
  }

  std::size_t size() const { return held_.size(); }

 private:
  struct Held {
    Event event;
    std::string topic;
    std::string key;
    Origin origin;
    std::uint64_t arrival;
  };
  // Gated samples first, by (producing step, topic rank, writer, key, seq);
  // then the others as they came.
  std::tuple<bool, std::uint64_t, int, std::string_view, std::string_view, std::uint64_t, std::uint64_t>
  order(const Held& h, const Manifest& m) const {
    const bool gated = m.gated(h.origin.writer) && h.origin.seq != 0;
    if (!gated) return {true, 0, 0, {}, {}, 0, h.arrival};
    return {false, h.origin.step, rank_(h.topic), h.origin.writer, h.key, h.origin.seq, 0};
  }

  std::function<int(std::string_view)> rank_;
  std::function<bool(std::string_view)> newest_only_;
  std::vector<Held> held_;
  std::uint64_t arrival_ = 0;
  std::map<std::tuple<std::string, std::string, std::string>, std::uint64_t, std::less<>> received_;
};

/// Streams a participant waits for although no manifest names them (the
/// navigator's tracks at the planner: written for step j before the
/// navigator acknowledges j, so due before step j + 1 begins). A key is
/// awaited only once a sample of it has been seen, and at most `patience`
/// of wall clock per step. A key a step gives up on is forgotten until its
/// next sample, so a source that stops (a navigator restarted without
/// tracking) costs one wait, not one on every later step.
class AwaitedStreams {
 public:
  using Clock = std::chrono::steady_clock;
  explicit AwaitedStreams(Clock::duration patience) : patience_(patience) {}

  /// A sample of `key` measured at `step` has arrived.
  void seen(const std::string& key, std::uint64_t step);

  struct Answer {
    bool wait = false;              ///< step k must wait for more samples
    std::vector<std::string> late;  ///< keys given up on now (and forgotten), in key order
  };
  /// Whether step `k` may go on at `now`: every awaited key has a sample
  /// measured at k - 1 or later, or the step has waited `patience`.
  Answer check(std::uint64_t k, Clock::time_point now);

  /// Steps that went on without an awaited key's sample.
  std::uint64_t gave_up() const { return gave_up_; }
  /// The keys awaited now.
  std::vector<std::string> awaited() const;

 private:
  Clock::duration patience_;
  std::map<std::string, std::uint64_t> newest_;  // newest measuring step per awaited key
  std::optional<Clock::time_point> since_;       // the step waiting now waits since
  std::uint64_t gave_up_ = 0;
};

}  // namespace fzm::lockstep
