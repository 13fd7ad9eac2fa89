#pragma once
// `fzm replay FILE --lockstep`, the part without DDS: a recorded lockstep run
// split into the steps fzm-sim played (what it wrote for step k, to be
// written again), the participants' recorded outputs (to be compared, not
// written), and the check of fresh participants' outputs against them.
// Protocol: docs/sim.md "Lockstep protocol"; the tool: docs/logger.md
// "Lockstep replay".
//
// Everything works on the recording's bytes and its stored IDL (no
// generated type), so the comparison is of the bytes the participants wrote:
// content, origin and all.

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "fzm/logger/readback.hpp"
#include "fzm/logger/store.hpp"

namespace fzm::logger {

// A recording that cannot be replayed in lockstep; the message names the
// file and says why (std::invalid_argument: exit status 2).
class LockstepReplayError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// One sample fzm-sim wrote, as recorded.
struct SimSample {
  std::string topic;
  std::uint64_t step = 0;  // the step it belongs to
  std::vector<std::uint8_t> data;
};

// What fzm-sim wrote for one step, in the order it writes them.
struct RecordedStep {
  std::uint64_t step = 0;
  bool running = true;                    // false: the final clock (the run is over; not awaited)
  std::vector<std::string> participants;  // Clock{k}.participants: the acks to wait for
  std::vector<std::string> robots;        // DriveCommand{k} recorded for these robots
  std::vector<std::string> arms;          // JointCommand{k} recorded for these arms
  std::vector<SimSample> before_clock;    // descriptions and goals (step 0), collisions, the world
  SimSample clock;                        // Clock{k}, manifest and all
  std::vector<SimSample> data;            // states, scans, arm states, proximity: re-sent while waiting
};

// Which output a participant's sample is: stamped samples by their origin
// (writer, seq), the others by the step they answer (commands, acks, arm
// status). Two samples with one identity must be equal, byte for byte.
struct OutputId {
  std::string topic;
  std::string key;           // the @key members, joined by '/'
  std::string writer;        // origin.writer; "" when identified by step
  std::uint64_t number = 0;  // origin.seq, else the step
  friend auto operator<=>(const OutputId&, const OutputId&) = default;
};

struct Output {
  OutputId id;
  std::uint64_t step = 0;  // the step it answers (origin.step or step)
  std::string type_name;
  std::vector<std::uint8_t> data;
};

// The identity of a participant's sample of `type_name` on `topic`;
// nullopt when it has none (unstamped and without a step: maps, heartbeats)
// or does not decode. `sim` is set when it is stamped by fzm-sim.
struct Identified {
  std::optional<Output> output;
  bool from_sim = false;
  std::string error;  // it did not decode
};
Identified identify(const StoredDecoders& decoders, std::string_view topic, const std::string& type_name,
                    const std::uint8_t* data, std::size_t size);

// Topics fzm-sim writes again while it waits for a step (docs/sim.md,
// "Repeats"): the per-step streams.
bool resent_while_waiting(std::string_view topic);

class LockstepRecording {
 public:
  // Reads the whole recording. Throws LockstepReplayError when it has no
  // lockstep clock with a manifest, several clock writers, a gap in the
  // steps, or a sample that does not decode.
  explicit LockstepRecording(LogFile& log);

  const std::vector<RecordedStep>& steps() const { return steps_; }
  // Every participant output of the run, by identity.
  const std::map<OutputId, Output>& outputs() const { return outputs_; }
  const StoredDecoders& decoders() const { return decoders_; }
  // The recorded type of a topic ("" when not recorded).
  std::string type_of(std::string_view topic) const;
  // Topics fzm-sim wrote (to write again) and topics the participants wrote
  // that have an identity (to read and compare), catalogue names.
  const std::set<std::string>& sim_topics() const { return sim_topics_; }
  const std::set<std::string>& output_topics() const { return output_topics_; }
  // Recorded samples of fzm-sim written again (a resend) and dropped here,
  // participant samples recorded twice with the same identity, and
  // participant samples without one (not compared).
  std::uint64_t sim_resends() const { return sim_resends_; }
  std::uint64_t output_repeats() const { return output_repeats_; }
  std::uint64_t uncompared() const { return uncompared_; }
  // Recorded samples of the same identity that differ (the recorded run
  // itself broke the protocol's "identically"): the first one is kept.
  std::uint64_t output_conflicts() const { return output_conflicts_; }

 private:
  StoredDecoders decoders_;
  std::map<std::string, std::string, std::less<>> types_;
  std::vector<RecordedStep> steps_;
  std::map<OutputId, Output> outputs_;
  std::set<std::string> sim_topics_;
  std::set<std::string> output_topics_;
  std::uint64_t sim_resends_ = 0;
  std::uint64_t output_repeats_ = 0;
  std::uint64_t uncompared_ = 0;
  std::uint64_t output_conflicts_ = 0;
};

// One difference between the recorded and the fresh run.
struct Mismatch {
  enum class Kind {
    kDiffers,     // the same output (identity) with other content
    kUnexpected,  // the fresh run wrote an output the recording does not hold
    kMissing,     // the recording holds an output the fresh run did not write
  };
  Kind kind = Kind::kDiffers;
  std::uint64_t step = 0;
  std::string topic;
  std::string key;
  std::string writer;  // origin.writer, or "" for step-identified outputs
  std::uint64_t number = 0;
  std::string field;     // kDiffers: the first member that differs ("delta_heading_rad", "origin.seq")
  std::string recorded;  // the sample (compact JSON), or that member's value
  std::string fresh;
};
const char* to_string(Mismatch::Kind kind);
// One line: "step 12, fzm/mobile/drive_cmd, key r1: delta_heading_rad recorded 0.1 fresh 0.2".
std::string describe(const Mismatch& m);

// The fresh participants' outputs as they arrive, against the recording,
// and the barrier's view of them (who has acknowledged which step).
class ReplayCheck {
 public:
  explicit ReplayCheck(const LockstepRecording& recording);

  // A sample a participant wrote on `topic` (not one the replay wrote).
  void observe(std::string_view topic, const std::uint8_t* data, std::size_t size);

  // Step k is answered: every participant Clock{k} names has acknowledged
  // it, every robot and arm with a recorded command for k has its fresh
  // command for k, and every output those acks list has arrived.
  bool answered(const RecordedStep& step) const;
  // What answered() still waits for ("ack navigator", "drive_cmd r1",
  // "fzm/nav/status r1 seq 4 from navigator").
  std::vector<std::string> waiting_for(const RecordedStep& step) const;
  // Every recorded output answering `step` has arrived.
  bool recorded_outputs_arrived(std::uint64_t step) const;

  // Ends the check: recorded outputs answering steps up to `awaited_through`
  // that never came are mismatches (kMissing); outputs of later steps (the
  // final state, which fzm-sim does not wait for) that only one side has
  // are counted in beyond_end(). nullopt: no step was answered.
  void finish(std::optional<std::uint64_t> awaited_through);

  const std::vector<Mismatch>& mismatches() const { return mismatches_; }  // by step, then arrival
  std::uint64_t mismatch_count() const { return mismatch_count_; }
  std::uint64_t compared() const { return compared_; }  // distinct fresh outputs with a recorded one
  std::uint64_t equal() const { return equal_; }
  std::uint64_t fresh_repeats() const { return fresh_repeats_; }
  std::uint64_t beyond_end() const { return beyond_end_; }
  std::uint64_t undecodable() const { return undecodable_; }
  // FNV-1a over every output (identity, then bytes) in identity order, of the
  // recording (up to the last step checked) and of the fresh run: equal when
  // nothing differs.
  std::uint64_t recorded_digest() const { return recorded_digest_; }
  std::uint64_t fresh_digest() const { return fresh_digest_; }

  // Mismatch details kept (the count goes on).
  static constexpr std::size_t kKeptMismatches = 50;

 private:
  void add(Mismatch m);
  const LockstepRecording& recording_;
  std::map<OutputId, Output> fresh_;
  std::map<std::string, std::set<std::uint64_t>, std::less<>> acked_;  // participant -> steps
  // participant -> step -> its ack's outputs (topic, key, seq)
  std::map<std::string, std::map<std::uint64_t, std::vector<OutputId>>, std::less<>> ack_marks_;
  std::set<std::pair<std::string, std::uint64_t>> commands_;                           // (topic/key, step)
  std::map<std::tuple<std::string, std::string, std::string>, std::uint64_t> newest_;  // (writer, topic, key)
  std::vector<Mismatch> mismatches_;
  std::set<OutputId> reported_;
  std::uint64_t mismatch_count_ = 0;
  std::uint64_t compared_ = 0;
  std::uint64_t equal_ = 0;
  std::uint64_t fresh_repeats_ = 0;
  std::uint64_t beyond_end_ = 0;
  std::uint64_t undecodable_ = 0;
  std::uint64_t recorded_digest_ = 0;
  std::uint64_t fresh_digest_ = 0;
  std::uint64_t last_awaited_ = 0;  // the recording's last step with a running clock
};

}  // namespace fzm::logger
