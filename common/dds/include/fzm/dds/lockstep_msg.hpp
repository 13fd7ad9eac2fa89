#pragma once
/// @file
/// The lockstep protocol's messages (fzm::msg::LockstepOrigin, OutputMark, StepAck,
/// the manifest in fzm::msg::Clock) to and from fzm::lockstep's plain types,
/// and a digest of any sample for the simulator's state hash. One place for
/// every DDS edge that takes part in the lockstep (docs/sim.md).

#include <cstdint>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "fzm/dds/topics.hpp"
#include "fzm/lockstep/lockstep.hpp"

namespace fzm::dds {

inline msg::LockstepOrigin to_msg(const lockstep::Origin& o) {
  msg::LockstepOrigin m;
  m.writer(o.writer);
  m.step(o.step);
  m.seq(o.seq);
  return m;
}

inline lockstep::Origin from_msg(const msg::LockstepOrigin& m) {
  return lockstep::Origin{m.writer().to_string(), m.step(), m.seq()};
}

inline std::vector<msg::OutputMark> to_msg(const std::vector<lockstep::Mark>& marks) {
  std::vector<msg::OutputMark> out;
  out.reserve(marks.size());
  for (const auto& k : marks) {
    msg::OutputMark m;
    m.writer(k.writer);
    m.topic(k.topic);
    m.key(k.key);
    m.seq(k.seq);
    out.push_back(std::move(m));
  }
  return out;
}

inline std::vector<lockstep::Mark> from_msg(const std::vector<msg::OutputMark>& marks) {
  std::vector<lockstep::Mark> out;
  out.reserve(marks.size());
  for (const auto& m : marks)
    out.push_back({m.writer().to_string(), m.topic().to_string(), m.key().to_string(), m.seq()});
  return out;
}

/// The manifest a clock sample carries; inactive (gates nothing) when the
/// clock came from a driver that does not speak the protocol.
inline lockstep::Manifest manifest_of(const msg::Clock& c) {
  std::vector<std::string> participants;
  for (const auto& p : c.participants()) participants.push_back(p);
  return lockstep::Manifest(std::move(participants), from_msg(c.manifest()));
}

inline msg::StepAck step_ack(const lockstep::OutputLedger& ledger, std::uint64_t step) {
  msg::StepAck a;
  a.participant(ledger.writer());
  a.step(step);
  a.outputs(to_msg(ledger.marks()));
  return a;
}

/// FNV-1a of a sample's CDR serialization: equal samples give equal digests
/// whoever wrote them, so the simulator folds the hierarchy's traffic into
/// its state hash without knowing each type's fields.
template <class T>
std::uint64_t digest(const T& sample) {
  typename PubSubTypeOf<T>::type type;
  T copy = sample;  // serialize() takes a non-const pointer
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  if (!type.serialize(&copy, &payload)) return 0;
  std::uint64_t h = 1469598103934665603ull;
  for (std::uint32_t i = 0; i < payload.length; ++i) {
    h ^= payload.data[i];
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace fzm::dds
