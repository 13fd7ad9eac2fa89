// `fzm replay FILE --lockstep`, the DDS edge: fzm-sim's side of the
// barrier (docs/sim.md, "Lockstep protocol") played from a recording. The
// stepping and the comparison are in the core (lockstep_replay.hpp).
#include <algorithm>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <ostream>
#include <set>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "fzm/contract/topics.hpp"
#include "fzm/logger/endpoints.hpp"
#include "fzm/logger/replay.hpp"

namespace fzm::logger {

namespace {

using SteadyClock = std::chrono::steady_clock;

SteadyClock::duration seconds(double s) {
  return std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(s));
}

// What the participants wrote, handed from the middleware's threads to the
// replay's own thread, which does all the checking.
struct Inbox {
  std::mutex mutex;
  std::condition_variable cv;
  std::deque<std::pair<std::string, std::vector<std::uint8_t>>> samples;
};

}  // namespace

LockstepReplayResult replay_lockstep(dds::Participant& participant, app::ShutdownSignal& shutdown,
                                     const LockstepRecording& recording, ReplayCheck& check,
                                     const LockstepReplayOptions& options) {
  LockstepReplayResult result;
  const auto& steps = recording.steps();
  result.recorded_steps = steps.size();
  if (!steps.empty()) result.participants = steps.front().participants;
  const auto catalogue = [&](const std::string& topic) {
    const CatalogueTopic* t = find_catalogue_topic(topic);
    if (t == nullptr || t->info.type_name != recording.type_of(topic))
      throw LockstepReplayError(topic + ": recorded as " + recording.type_of(topic) +
                                ", which is not this build's type for that topic");
    return t;
  };

  // fzm-sim's writers, with the contract's QoS (the ones fzm-sim has).
  std::map<std::string, std::unique_ptr<RawWriter>, std::less<>> writers;
  for (const std::string& topic : recording.sim_topics()) {
    const CatalogueTopic* t = catalogue(topic);
    writers.emplace(topic, std::make_unique<RawWriter>(participant, t->info, qos_of(t->info)));
  }
  // Readers of what the participants write: the barrier's acks and
  // commands, and every topic with a recorded output to compare.
  std::set<std::string> read = recording.output_topics();
  read.insert(std::string(contract::topics::kStepAck.name));
  bool robots = false, arms = false;
  for (const RecordedStep& s : steps) {
    robots = robots || !s.robots.empty();
    arms = arms || !s.arms.empty();
  }
  if (robots) read.insert(std::string(contract::topics::kDriveCommand.name));
  if (arms) read.insert(std::string(contract::topics::kJointCommand.name));
  Inbox inbox;
  const auto& own = participant.native().guid().guidPrefix.value;
  std::map<std::string, std::unique_ptr<RawReader>, std::less<>> readers;
  for (const std::string& topic : read) {
    const CatalogueTopic* t = find_catalogue_topic(topic);
    if (t == nullptr) continue;
    if (!recording.type_of(topic).empty()) catalogue(topic);
    readers.emplace(
        topic, std::make_unique<RawReader>(
                   participant, t->info, recording_qos(t->info),
                   [&inbox, &own, topic](std::vector<std::uint8_t>&& bytes, const dds::SampleMeta& meta) {
                     // Our own samples (a topic both sides write) are not answers.
                     if (std::equal(own, own + 12, meta.writer_guid.begin())) return;
                     {
                       std::lock_guard lock(inbox.mutex);
                       inbox.samples.emplace_back(topic, std::move(bytes));
                     }
                     inbox.cv.notify_one();
                   }));
  }

  // Like fzm-sim before step 0: the participants' ack and command writers
  // and the state readers are there (docs/sim.md: a match can be one-sided;
  // the re-sends make that harmless).
  const auto start = SteadyClock::now();
  const auto matched = [&]() -> std::string {
    std::string missing;
    const auto need = [&](bool ok, const std::string& what) {
      if (!ok) missing += (missing.empty() ? "" : ", ") + what;
    };
    need(readers.at(std::string(contract::topics::kStepAck.name))->matched() >= result.participants.size(),
         "step-ack writers of " + std::to_string(result.participants.size()) + " participant(s)");
    if (robots)
      need(readers.at(std::string(contract::topics::kDriveCommand.name))->matched() > 0,
           "a drive command writer");
    if (arms)
      need(readers.at(std::string(contract::topics::kJointCommand.name))->matched() > 0,
           "a joint command writer");
    for (const auto& topic : {contract::topics::kMobileState.name, contract::topics::kArmState.name}) {
      const auto w = writers.find(topic);
      if (w != writers.end()) need(w->second->matched() > 0, "a reader of " + std::string(topic));
    }
    return missing;
  };
  while (!matched().empty()) {
    if (SteadyClock::now() - start > seconds(options.match_timeout_s))
      throw std::runtime_error("the participants did not appear within " +
                               std::to_string(options.match_timeout_s) + " s: no " + matched());
    if (shutdown.wait_for(std::chrono::milliseconds(10))) {
      result.interrupted = true;
      return result;
    }
  }

  const auto write = [&](const std::vector<SimSample>& samples) {
    for (const SimSample& s : samples) {
      bool ok = false;
      for (int attempt = 0; attempt < 20 && !ok && !shutdown.requested(); ++attempt)
        ok = writers.at(s.topic)->write(s.data);
      if (!ok) spdlog::warn("step {}: the middleware refused a sample of {}", s.step, s.topic);
    }
  };
  const auto take = [&](std::unique_lock<std::mutex>& lock) {
    while (!inbox.samples.empty()) {
      auto [topic, bytes] = std::move(inbox.samples.front());
      inbox.samples.pop_front();
      lock.unlock();
      check.observe(topic, bytes.data(), bytes.size());
      lock.lock();
    }
  };

  const auto t0 = SteadyClock::now();
  for (const RecordedStep& step : steps) {
    if (options.max_steps > 0 && result.steps >= options.max_steps) break;
    write(step.before_clock);
    write({step.clock});
    write(step.data);
    ++result.steps;
    std::unique_lock lock(inbox.mutex);
    if (!step.running) {
      // The final state: fzm-sim does not wait for answers to it, but
      // compare those the recording holds.
      const auto until = SteadyClock::now() + seconds(options.final_grace_s);
      for (;;) {
        take(lock);
        if (check.recorded_outputs_arrived(step.step) || SteadyClock::now() >= until) break;
        inbox.cv.wait_until(lock, until);
      }
      break;
    }
    const auto deadline = SteadyClock::now() + seconds(options.step_timeout_s);
    auto resend = SteadyClock::now() + seconds(options.resend_interval_s);
    for (;;) {
      take(lock);
      if (check.answered(step)) break;
      if (shutdown.requested()) {
        result.interrupted = true;
        break;
      }
      const auto now = SteadyClock::now();
      if (now >= deadline) {
        result.timed_out = true;
        result.timeout_step = step.step;
        for (const auto& w : check.waiting_for(step))
          result.timeout += (result.timeout.empty() ? "" : ", ") + w;
        break;
      }
      if (now >= resend) {
        lock.unlock();
        write(step.data);
        lock.lock();
        ++result.resends;
        resend = now + seconds(options.resend_interval_s);
        continue;
      }
      inbox.cv.wait_until(lock, std::min({deadline, resend, now + std::chrono::milliseconds(50)}));
    }
    if (result.timed_out || result.interrupted) break;
    result.awaited_through = step.step;
    result.answered = true;
    if (options.stop_on_mismatch && check.mismatch_count() > 0) break;
  }
  {
    // Late repeats of the last answers: compared too.
    std::unique_lock lock(inbox.mutex);
    inbox.cv.wait_for(lock, std::chrono::milliseconds(100));
    take(lock);
  }
  result.wall_s = std::chrono::duration<double>(SteadyClock::now() - t0).count();
  readers.clear();  // no callback after this
  check.finish(result.answered ? std::optional<std::uint64_t>(result.awaited_through) : std::nullopt);
  return result;
}

void write_lockstep_report(std::ostream& out, const LockstepRecording& recording, const ReplayCheck& check,
                           const LockstepReplayResult& result) {
  std::string names;
  for (const auto& p : result.participants) names += (names.empty() ? "" : ", ") + p;
  out << "lockstep replay: " << result.steps << " of " << result.recorded_steps << " steps in "
      << fmt::format("{:.2f}", result.wall_s) << " s ("
      << fmt::format("{:.0f}", result.wall_s > 0 ? static_cast<double>(result.steps) / result.wall_s : 0.0)
      << " steps/s), participants: " << (names.empty() ? "(none)" : names) << ", " << result.resends
      << " re-sends\n";
  out << "compared " << check.compared() << " outputs, " << check.equal() << " equal ("
      << check.fresh_repeats() << " repeats; " << check.beyond_end() << " after the last awaited step, "
      << recording.uncompared() << " recorded samples without an identity not compared)\n";
  out << fmt::format("outputs digest: recorded {:016x}, fresh {:016x}\n", check.recorded_digest(),
                     check.fresh_digest());
  if (result.timed_out)
    out << "timed out at step " << result.timeout_step << " waiting for: " << result.timeout << "\n";
  if (result.interrupted) out << "interrupted\n";
  out << "mismatches: " << check.mismatch_count() << "\n";
  if (check.mismatch_count() > 0) {
    out << "first mismatch: " << describe(check.mismatches().front()) << "\n";
    for (std::size_t i = 1; i < check.mismatches().size() && i < 10; ++i)
      out << "  then: " << describe(check.mismatches()[i]) << "\n";
  }
}

}  // namespace fzm::logger
