#include "fzm/sim/lockstep.hpp"

#include <algorithm>
#include <utility>

#include <spdlog/spdlog.h>

namespace fzm::sim {

namespace {

Lockstep::TimePoint::duration seconds(double s) {
  return std::chrono::duration_cast<Lockstep::TimePoint::duration>(std::chrono::duration<double>(s));
}

}  // namespace

Lockstep::Lockstep(Config config) : config_(std::move(config)) {
  for (const auto& id : config_.robots) participants_.push_back(robot(id));
  for (const auto& id : config_.arms) participants_.push_back(arm(id));
  for (const auto& name : config_.participants) participants_.push_back(name);
  outputs_ = lockstep::Manifest(config_.participants, {});
}

bool Lockstep::awaited(std::string_view participant) const {
  return std::find(participants_.begin(), participants_.end(), participant) != participants_.end();
}

Lockstep::Answer Lockstep::answer(std::string_view participant, std::uint64_t step) {
  if (!awaited(participant)) return Answer::kNotAwaited;
  auto it = answered_.find(participant);
  if (it == answered_.end()) {
    answered_.emplace(std::string(participant), step);
  } else {
    it->second = step;
  }
  if (step == step_) return Answer::kCurrent;
  return step < step_ ? Answer::kEarlier : Answer::kLater;
}

Lockstep::Answer Lockstep::acknowledge(std::string_view participant, std::uint64_t step,
                                       const std::vector<lockstep::Mark>& outputs) {
  const Answer a = answer(participant, step);
  if (a != Answer::kNotAwaited) {
    // A participant lists only what it wrote itself; anything else is ignored.
    std::vector<lockstep::Mark> own;
    for (const auto& m : outputs)
      if (m.writer == participant) own.push_back(m);
    outputs_.merge(own);
  }
  return a;
}

void Lockstep::begin(std::uint64_t step, TimePoint now) {
  step_ = step;
  timeout_s_ =
      step == 0 && config_.first_step_timeout_s > 0 ? config_.first_step_timeout_s : config_.step_timeout_s;
  deadline_ = now + seconds(timeout_s_);
  next_resend_ = now + seconds(config_.resend_interval_s);
  ended_ = false;
  verdict_ = Next::kWait;
}

bool Lockstep::complete() const {
  return inputs_complete_ &&
         std::all_of(participants_.begin(), participants_.end(), [&](const std::string& p) {
           auto it = answered_.find(p);
           return it != answered_.end() && it->second == step_;
         });
}

std::vector<std::string> Lockstep::missing() const {
  std::vector<std::string> out;
  for (const auto& p : participants_) {
    auto it = answered_.find(p);
    if (it == answered_.end() || it->second != step_) out.push_back(p);
  }
  if (!inputs_complete_) out.push_back("the samples they listed");
  return out;
}

Lockstep::Next Lockstep::poll(TimePoint now) {
  if (ended_) return verdict_;
  if (complete()) {
    ended_ = true;
    verdict_ = Next::kAdvance;
    consecutive_ = 0;
    return verdict_;
  }
  if (now >= deadline_) {
    ended_ = true;
    verdict_ = Next::kTimeout;
    ++timeouts_;
    ++consecutive_;
    std::string who;
    for (const auto& m : missing()) who += (who.empty() ? "" : ", ") + m;
    spdlog::warn("step {}: lockstep timeout after {} s waiting for {} ({} in a row)", step_, timeout_s_, who,
                 consecutive_);
    return verdict_;
  }
  if (now >= next_resend_) {
    next_resend_ = now + seconds(config_.resend_interval_s);
    return Next::kResend;
  }
  return Next::kWait;
}

Lockstep::TimePoint Lockstep::wake_at() const {
  return std::min(deadline_, next_resend_);
}

bool Lockstep::controllers_answered(std::uint64_t step) const {
  const std::size_t controllers = config_.robots.size() + config_.arms.size();
  return std::all_of(participants_.begin(), participants_.begin() + static_cast<std::ptrdiff_t>(controllers),
                     [&](const std::string& p) {
                       auto it = answered_.find(p);
                       return it != answered_.end() && it->second >= step;
                     });
}

bool Lockstep::applies(std::string_view participant, std::uint64_t step) const {
  return step == step_ || !awaited(participant);
}

}  // namespace fzm::sim
