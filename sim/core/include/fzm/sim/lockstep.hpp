#pragma once
// The lockstep barrier: step k of the simulation advances only when every
// controller the scenario names (`lockstep: {robots, arms}`) has answered
// step k with its command, every participant it names (`lockstep:
// {participants}`) has acknowledged step k (fzm/sim/step_ack), and every
// sample those acknowledgements list that the simulator itself reads has
// arrived — or when it has waited the step timeout. It is the heart of the
// simulator's determinism, so it lives here without DDS and without a real
// clock: the caller passes the time in and does the waiting, the publishing
// and the locking (fzm-sim's node holds it under its inbox mutex, fed by the
// middleware's listener threads). Protocol: docs/sim.md.

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "fzm/lockstep/lockstep.hpp"

namespace fzm::sim {

class Lockstep {
 public:
  using TimePoint = std::chrono::steady_clock::time_point;

  struct Config {
    std::vector<std::string> robots;        // a DriveCommand per robot per step
    std::vector<std::string> arms;          // a JointCommand per arm per step
    std::vector<std::string> participants;  // a StepAck per participant per step
    double step_timeout_s = 2.0;            // then the step advances without them
    double resend_interval_s = 0.25;        // republish the step's data while waiting this long
    int max_consecutive_timeouts = 25;      // then the run gives up
    // Step 0 waits this long instead (0: step_timeout_s): participants may
    // still be starting, and a step that times out is no longer a fact.
    double first_step_timeout_s = 0.0;
  };

  // A participant is named "robot/<id>" or "arm/<id>" for a command, or by
  // its own name for an acknowledgement (robots, arms, then participants, in
  // the scenario's order: the order of missing() and of the timeout's log line).
  static std::string robot(std::string_view id) { return "robot/" + std::string(id); }
  static std::string arm(std::string_view id) { return "arm/" + std::string(id); }

  // What an answer was, against the step being waited for.
  enum class Answer {
    kCurrent,     // for the current step
    kEarlier,     // for an earlier step: late or a duplicate; it does not count
    kLater,       // for a step not published yet; it does not count
    kNotAwaited,  // from a participant the scenario does not wait for: ignored
  };

  // What the caller does next while waiting for the current step.
  enum class Next {
    kAdvance,  // every participant has answered the current step
    kWait,     // wait for an answer, at most until wake_at()
    kResend,   // republish the step's data (a controller that joined late or lost a sample), then poll again
    kTimeout,  // the step timeout has passed: advance without the missing ones (counted and logged)
  };

  explicit Lockstep(Config config);

  const Config& config() const { return config_; }
  bool awaited(std::string_view participant) const;

  // Records a participant's answer, stamped with the step it answers. The
  // latest answer is the one that counts (as the node keeps only the latest
  // command of each controller): an answer to an earlier step that arrives
  // after the current one undoes it.
  Answer answer(std::string_view participant, std::uint64_t step);
  // Records a participant's StepAck: an answer, and the outputs it lists
  // (cumulative; merged into outputs() when the participant is awaited).
  Answer acknowledge(std::string_view participant, std::uint64_t step,
                     const std::vector<lockstep::Mark>& outputs);
  // Everything the awaited participants have said they wrote, with the
  // scenario's participants: the next step's manifest, less fzm-sim's own marks.
  const lockstep::Manifest& outputs() const { return outputs_; }
  // Whether the samples outputs() lists that the simulator reads have all
  // arrived (the caller knows what it has received); complete() needs it.
  void set_inputs_complete(bool complete) { inputs_complete_ = complete; }

  // Starts waiting for `step` at `now`: the timeout and the first resend are
  // counted from here. Answers already recorded for `step` count.
  void begin(std::uint64_t step, TimePoint now);
  std::uint64_t step() const { return step_; }

  // Every awaited participant's latest answer is for the current step.
  bool complete() const;
  // The awaited participants without an answer to the current step.
  std::vector<std::string> missing() const;

  // Where the wait for the current step stands at `now`. kAdvance and
  // kTimeout end the step (counted once; polling again repeats the verdict);
  // kResend moves the next resend to now + the resend interval.
  Next poll(TimePoint now);
  // kWait: the earlier of the timeout and the next resend.
  TimePoint wake_at() const;

  // Whether every awaited robot and arm (the controllers; not the
  // participants' acknowledgements) has answered `step` or a later one: in
  // real time, asked as step `step` ends, it says the controllers answered
  // within the step. True when the scenario awaits no controller.
  bool controllers_answered(std::uint64_t step) const;

  // A command stamped `step` from `participant` may be applied to the
  // current step: it answers it, or its sender is not awaited.
  bool applies(std::string_view participant, std::uint64_t step) const;

  // The step timeouts of the run, and the ones since the last step that
  // advanced complete; the run gives up when the latter reaches the maximum.
  std::uint64_t timeouts() const { return timeouts_; }
  int consecutive_timeouts() const { return consecutive_; }
  bool give_up() const { return consecutive_ >= config_.max_consecutive_timeouts; }

 private:
  Config config_;
  std::vector<std::string> participants_;                       // robots, then arms
  std::map<std::string, std::uint64_t, std::less<>> answered_;  // latest answered step
  lockstep::Manifest outputs_;
  bool inputs_complete_ = true;
  std::uint64_t step_ = 0;
  double timeout_s_ = 0.0;  // of the current step
  TimePoint deadline_{};
  TimePoint next_resend_{};
  bool ended_ = false;  // the current step's verdict is in
  Next verdict_ = Next::kWait;
  std::uint64_t timeouts_ = 0;
  int consecutive_ = 0;
};

}  // namespace fzm::sim
