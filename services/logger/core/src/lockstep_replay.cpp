#include "fzm/logger/lockstep_replay.hpp"

#include <algorithm>
#include <sstream>

#include "fzm/contract/topics.hpp"
#include "fzm/logger/format.hpp"

namespace fzm::logger {

namespace topics = contract::topics;

namespace {

constexpr std::string_view kSimWriter = "sim";  // fzm::lockstep::kSimulator (docs/sim.md)

bool is(std::string_view topic, const contract::TopicSpec& spec) {
  return topic == spec.name;
}

// Not step data: liveliness and the logger's own status.
bool ignored(std::string_view topic) {
  return is(topic, topics::kHeartbeat) || is(topic, topics::kLoggerStatus);
}

std::uint64_t unsigned_field(const Value& v, std::string_view name, bool* present = nullptr) {
  const Value* f = v.field(name);
  if (present) *present = f != nullptr && (f->kind == Value::Kind::kUInt || f->kind == Value::Kind::kInt);
  if (f == nullptr) return 0;
  if (f->kind == Value::Kind::kUInt) return f->u;
  if (f->kind == Value::Kind::kInt) return static_cast<std::uint64_t>(f->i);
  return 0;
}

std::string string_field(const Value& v, std::string_view name) {
  const Value* f = v.field(name);
  return f != nullptr && (f->kind == Value::Kind::kString || f->kind == Value::Kind::kEnum) ? f->s
                                                                                            : std::string();
}

std::string text(const Value& v) {
  if (v.kind == Value::Kind::kString) return json_string(v.s);
  if (v.kind == Value::Kind::kEnum) return v.s;
  if (v.kind == Value::Kind::kStruct || v.kind == Value::Kind::kSequence) {
    std::ostringstream out;
    write_json(out, v);
    std::string s = out.str();
    if (s.size() > 400) s = s.substr(0, 397) + "...";
    return s;
  }
  return scalar_text(v);
}

std::string key_text(const StructDef* def, const Value& v) {
  std::string key;
  if (def == nullptr) return key;
  for (const Field& f : def->fields) {
    if (!f.key) continue;
    const Value* m = v.field(f.name);
    if (m == nullptr) continue;
    if (!key.empty()) key += '/';
    key += m->kind == Value::Kind::kString || m->kind == Value::Kind::kEnum ? m->s : scalar_text(*m);
  }
  return key;
}

// The first member where `a` and `b` differ: its dotted path, and both values.
bool first_difference(const Value& a, const Value& b, const std::string& path, Mismatch& out) {
  if (a.kind != b.kind || a.kind == Value::Kind::kBool || a.kind == Value::Kind::kInt ||
      a.kind == Value::Kind::kUInt || a.kind == Value::Kind::kFloat || a.kind == Value::Kind::kString ||
      a.kind == Value::Kind::kEnum) {
    if (a == b) return false;
    out.field = path;
    out.recorded = text(a);
    out.fresh = text(b);
    return true;
  }
  if (a.kind == Value::Kind::kStruct) {
    for (std::size_t i = 0; i < a.fields.size() && i < b.fields.size(); ++i) {
      const std::string p = path.empty() ? a.fields[i].first : path + "." + a.fields[i].first;
      if (first_difference(a.fields[i].second, b.fields[i].second, p, out)) return true;
    }
    return false;
  }
  if (a.items.size() != b.items.size()) {
    out.field = path + ".length";
    out.recorded = std::to_string(a.items.size());
    out.fresh = std::to_string(b.items.size());
    return true;
  }
  for (std::size_t i = 0; i < a.items.size(); ++i) {
    if (first_difference(a.items[i], b.items[i], path + "[" + std::to_string(i) + "]", out)) return true;
  }
  return false;
}

void fnv(std::uint64_t& h, const void* data, std::size_t size) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 1099511628211ULL;
  }
}

std::uint64_t digest(const std::map<OutputId, Output>& outputs, std::uint64_t through) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const auto& [id, o] : outputs) {
    if (o.step > through) continue;
    for (const std::string* s : {&id.topic, &id.key, &id.writer}) fnv(h, s->data(), s->size() + 1);
    fnv(h, &id.number, sizeof id.number);
    fnv(h, o.data.data(), o.data.size());
  }
  return h;
}

std::string command_slot(std::string_view topic, std::string_view key) {
  return std::string(topic) + "/" + std::string(key);
}

}  // namespace

bool resent_while_waiting(std::string_view topic) {
  return is(topic, topics::kMobileState) || is(topic, topics::kRangeScan) || is(topic, topics::kArmState) ||
         is(topic, topics::kLinkProximity);
}

Identified identify(const StoredDecoders& decoders, std::string_view topic, const std::string& type_name,
                    const std::uint8_t* data, std::size_t size) {
  Identified out;
  const DecodeResult r = decoders.decode(type_name, data, size);
  if (!r) {
    out.error = std::string(topic) + ": " + r.error;
    return out;
  }
  const Value& v = *r.value;
  const TypeRegistry* registry = decoders.registry(type_name);
  Output o;
  o.id.topic = std::string(topic);
  o.id.key = key_text(registry ? registry->find_struct(type_name) : nullptr, v);
  o.type_name = type_name;
  if (const Value* origin = v.field("origin"); origin != nullptr && unsigned_field(*origin, "seq") != 0) {
    o.id.writer = string_field(*origin, "writer");
    o.id.number = unsigned_field(*origin, "seq");
    o.step = unsigned_field(*origin, "step");
    out.from_sim = o.id.writer == kSimWriter;
  } else {
    bool has_step = false;
    o.step = unsigned_field(v, "step", &has_step);
    if (!has_step) return out;
    o.id.number = o.step;
  }
  // Compared by content: the canonical encoding (little-endian, zero
  // padding). The writer's own bytes may differ in alignment padding, which
  // Fast CDR does not clear (seen on fzm/mission/step_status).
  try {
    o.data = registry ? encode_cdr(*registry, type_name, v) : std::vector<std::uint8_t>(data, data + size);
  } catch (const std::invalid_argument& e) {
    out.error = std::string(topic) + ": " + e.what();
    return out;
  }
  out.output = std::move(o);
  return out;
}

// ------------------------------------------------------------ recording

LockstepRecording::LockstepRecording(LogFile& log) : decoders_(log.types()) {
  const std::string file = log.path();
  std::map<std::int64_t, const StoredTopic*> by_id;
  for (const auto& t : log.topics()) {
    by_id[t.id] = &t;
    types_[t.info.name] = t.info.type_name;
  }
  const StoredTopic* clock = log.find_topic(topics::kClock.name);
  if (clock == nullptr || clock->samples == 0)
    throw LockstepReplayError(file + ": no " + std::string(topics::kClock.name) +
                              " in the recording: not a simulated run");
  // fzm-sim is the participant (GUID prefix) that wrote the clock; all its
  // writers share that prefix, so its unstamped samples are known too.
  std::set<std::vector<std::uint8_t>> prefixes;
  log.for_each_sample({clock->id}, [&](const StoredSample& s) {
    prefixes.emplace(s.writer_guid.begin(), s.writer_guid.begin() + 12);
    return true;
  });
  if (prefixes.size() != 1)
    throw LockstepReplayError(file + ": " + std::to_string(prefixes.size()) +
                              " processes wrote the clock; a lockstep replay needs one fzm-sim");
  const std::vector<std::uint8_t> sim = *prefixes.begin();

  std::map<std::uint64_t, RecordedStep> steps;
  std::map<std::uint64_t, std::set<std::string>> robots, arms;
  std::set<std::tuple<std::string, std::string, std::uint64_t>> streamed;  // resent topics: kept once
  std::vector<SimSample> stray;  // sim samples before we know their step's clock
  bool manifest = false;
  bool lockstep_mode = true;
  std::string error;
  log.for_each_sample({}, [&](const StoredSample& s) {
    const StoredTopic* t = by_id.at(s.topic_id);
    const std::string& topic = t->info.name;
    if (ignored(topic)) return true;
    const bool from_sim = std::equal(sim.begin(), sim.end(), s.writer_guid.begin());
    if (!from_sim) {
      Identified x = identify(decoders_, topic, t->info.type_name, s.data, s.size);
      if (!x.error.empty()) {
        error = x.error;
        return false;
      }
      if (!x.output || x.from_sim) {
        ++uncompared_;
        return true;
      }
      Output& o = *x.output;
      output_topics_.insert(topic);
      if (is(topic, topics::kDriveCommand)) robots[o.step].insert(o.id.key);
      if (is(topic, topics::kJointCommand)) arms[o.step].insert(o.id.key);
      auto [it, inserted] = outputs_.try_emplace(o.id, o);
      if (!inserted) ++(it->second.data == o.data ? output_repeats_ : output_conflicts_);
      return true;
    }
    const DecodeResult r = decoders_.decode(t->info.type_name, s.data, s.size);
    if (!r) {
      error = topic + ": " + r.error;
      return false;
    }
    const Value& v = *r.value;
    SimSample sample{topic, 0, std::vector<std::uint8_t>(s.data, s.data + s.size)};
    sim_topics_.insert(topic);
    if (is(topic, topics::kClock)) {
      sample.step = unsigned_field(v, "step");
      const Value* marks = v.field("manifest");
      const Value* names = v.field("participants");
      if ((marks && !marks->items.empty()) || (names && !names->items.empty())) manifest = true;
      if (string_field(v, "mode") != "CLOCK_MODE_LOCKSTEP") lockstep_mode = false;
      auto& step = steps[sample.step];
      if (!step.clock.data.empty()) {
        ++sim_resends_;
        return true;
      }
      step.step = sample.step;
      const Value* running = v.field("running");
      step.running = running == nullptr || running->b;
      if (names)
        for (const Value& n : names->items) step.participants.push_back(n.s);
      step.clock = std::move(sample);
      return true;
    }
    const Value* origin = v.field("origin");
    sample.step = origin != nullptr && unsigned_field(*origin, "seq") != 0 ? unsigned_field(*origin, "step")
                                                                           : unsigned_field(v, "step");
    if (resent_while_waiting(topic)) {
      const std::string key =
          key_text(decoders_.registry(t->info.type_name)
                       ? decoders_.registry(t->info.type_name)->find_struct(t->info.type_name)
                       : nullptr,
                   v);
      if (!streamed.emplace(topic, key, sample.step).second) {
        ++sim_resends_;
        return true;
      }
      steps[sample.step].data.push_back(std::move(sample));
    } else {
      steps[sample.step].before_clock.push_back(std::move(sample));
    }
    return true;
  });
  if (!error.empty()) throw LockstepReplayError(file + ": a sample that does not decode: " + error);
  if (!lockstep_mode) throw LockstepReplayError(file + ": the run's clock is not in lockstep mode");
  if (!manifest)
    throw LockstepReplayError(file +
                              ": the clock carries no participants and no manifest (a real-time run, or one "
                              "recorded before the lockstep protocol): replay it by its timing instead");
  // Why a step can be missing: the logger fell behind a keep-last 1 writer
  // (DDS counted the samples lost), or it began late.
  std::string losses;
  for (const auto& t : log.topics())
    if (t.lost > 0 && !ignored(t.info.name))
      losses += (losses.empty() ? "" : ", ") + t.info.name + " " + std::to_string(t.lost);
  const std::string why = losses.empty()
                              ? " (a recording that began late or was cut: record with `fzm run --record`)"
                              : " (the logger lost samples: " + losses + "; record the run again)";
  std::uint64_t last_clock = 0;
  for (const auto& [k, step] : steps)
    if (!step.clock.data.empty()) last_clock = k;
  std::uint64_t expected = 0;
  for (auto& [k, step] : steps) {
    // Samples of a step whose clock is not recorded: after the final clock
    // (a collision of the last advance) they are dropped; before it the
    // recording has a hole.
    if (step.clock.data.empty() && k > last_clock) continue;
    if (k != expected || step.clock.data.empty()) {
      const std::uint64_t to = step.clock.data.empty() ? k : k - 1;
      throw LockstepReplayError(file + ": no clock for step" +
                                (to > expected ? "s " + std::to_string(expected) + "-" : " ") +
                                std::to_string(to) + why);
    }
    ++expected;
    step.robots.assign(robots[k].begin(), robots[k].end());
    step.arms.assign(arms[k].begin(), arms[k].end());
    steps_.push_back(std::move(step));
  }
}

std::string LockstepRecording::type_of(std::string_view topic) const {
  const auto it = types_.find(topic);
  return it == types_.end() ? std::string() : it->second;
}

// ------------------------------------------------------------ check

const char* to_string(Mismatch::Kind kind) {
  switch (kind) {
    case Mismatch::Kind::kDiffers:
      return "differs";
    case Mismatch::Kind::kUnexpected:
      return "not in the recording";
    case Mismatch::Kind::kMissing:
      return "not written by the fresh run";
  }
  return "?";
}

std::string describe(const Mismatch& m) {
  std::ostringstream out;
  out << "step " << m.step << ", " << m.topic << ", key " << (m.key.empty() ? "(none)" : m.key);
  if (!m.writer.empty()) out << ", " << m.writer << " seq " << m.number;
  out << ": " << to_string(m.kind);
  if (m.kind == Mismatch::Kind::kDiffers)
    out << " in " << m.field << ": recorded " << m.recorded << ", fresh " << m.fresh;
  else if (m.kind == Mismatch::Kind::kUnexpected)
    out << ": fresh " << m.fresh;
  else
    out << ": recorded " << m.recorded;
  return out.str();
}

ReplayCheck::ReplayCheck(const LockstepRecording& recording) : recording_(recording) {
  for (const RecordedStep& s : recording_.steps())
    if (s.running) last_awaited_ = s.step;
}

void ReplayCheck::add(Mismatch m) {
  ++mismatch_count_;
  if (mismatches_.size() < kKeptMismatches) mismatches_.push_back(std::move(m));
}

void ReplayCheck::observe(std::string_view topic, const std::uint8_t* data, std::size_t size) {
  Identified x = identify(recording_.decoders(), topic, recording_.type_of(topic), data, size);
  if (!x.error.empty()) {
    ++undecodable_;
    return;
  }
  if (!x.output || x.from_sim) return;
  const Output& o = *x.output;
  // The barrier's view.
  if (is(topic, topics::kStepAck)) {
    acked_[o.id.key].insert(o.step);
    const DecodeResult r = recording_.decoders().decode(o.type_name, data, size);
    std::vector<OutputId> marks;
    if (const Value* outputs = r ? r.value->field("outputs") : nullptr) {
      for (const Value& m : outputs->items)
        marks.push_back({string_field(m, "topic"), string_field(m, "key"), string_field(m, "writer"),
                         unsigned_field(m, "seq")});
    }
    ack_marks_[o.id.key][o.step] = std::move(marks);
  }
  if (is(topic, topics::kDriveCommand) || is(topic, topics::kJointCommand))
    commands_.insert({command_slot(topic, o.id.key), o.step});
  if (!o.id.writer.empty()) {
    auto& newest = newest_[{o.id.writer, o.id.topic, o.id.key}];
    newest = std::max(newest, o.id.number);
  }
  // The comparison.
  const auto [it, first] = fresh_.try_emplace(o.id, o);
  if (!first) {
    if (it->second.data == o.data) {
      ++fresh_repeats_;
      return;
    }
  }
  if (reported_.count(o.id) != 0) return;
  const auto rec = recording_.outputs().find(o.id);
  Mismatch m;
  m.step = o.step;
  m.topic = o.id.topic;
  m.key = o.id.key;
  m.writer = o.id.writer;
  m.number = o.id.number;
  if (rec == recording_.outputs().end()) {
    if (o.step > last_awaited_) {
      ++beyond_end_;  // the final state's answer: fzm-sim did not wait for it, the logger may not have it
      return;
    }
    const DecodeResult r = recording_.decoders().decode(o.type_name, data, size);
    m.kind = Mismatch::Kind::kUnexpected;
    m.fresh = r ? text(*r.value) : "(undecodable)";
    reported_.insert(o.id);
    add(std::move(m));
    return;
  }
  if (first) ++compared_;
  if (rec->second.data == o.data) {
    if (first) ++equal_;
    return;
  }
  const DecodeResult a =
      recording_.decoders().decode(o.type_name, rec->second.data.data(), rec->second.data.size());
  const DecodeResult b = recording_.decoders().decode(o.type_name, o.data.data(), o.data.size());
  m.kind = Mismatch::Kind::kDiffers;
  if (!(a && b && first_difference(*a.value, *b.value, "", m))) {
    // Cannot happen with canonical encodings; say so rather than hide it.
    m.field = "(serialized bytes)";
    m.recorded = std::to_string(rec->second.data.size()) + " bytes";
    m.fresh = std::to_string(o.data.size()) + " bytes";
  }
  reported_.insert(o.id);
  add(std::move(m));
}

bool ReplayCheck::answered(const RecordedStep& step) const {
  const std::uint64_t k = step.step;
  for (const std::string& p : step.participants) {
    const auto it = acked_.find(p);
    if (it == acked_.end() || it->second.count(k) == 0) return false;
  }
  for (const std::string& r : step.robots)
    if (commands_.count({command_slot(topics::kDriveCommand.name, r), k}) == 0) return false;
  for (const std::string& a : step.arms)
    if (commands_.count({command_slot(topics::kJointCommand.name, a), k}) == 0) return false;
  for (const std::string& p : step.participants) {
    const auto& by_step = ack_marks_.at(p);
    const auto marks = by_step.find(k);
    if (marks == by_step.end()) return false;
    for (const OutputId& m : marks->second) {
      if (recording_.output_topics().count(m.topic) == 0) continue;  // not read here
      const auto it = newest_.find({m.writer, m.topic, m.key});
      if (it == newest_.end() || it->second < m.number) return false;
    }
  }
  return true;
}

std::vector<std::string> ReplayCheck::waiting_for(const RecordedStep& step) const {
  std::vector<std::string> out;
  const std::uint64_t k = step.step;
  for (const std::string& p : step.participants) {
    const auto it = acked_.find(p);
    if (it == acked_.end() || it->second.count(k) == 0) out.push_back("the ack of " + p);
  }
  for (const std::string& r : step.robots)
    if (commands_.count({command_slot(topics::kDriveCommand.name, r), k}) == 0)
      out.push_back("the drive command of " + r);
  for (const std::string& a : step.arms)
    if (commands_.count({command_slot(topics::kJointCommand.name, a), k}) == 0)
      out.push_back("the joint command of " + a);
  for (const std::string& p : step.participants) {
    const auto by_step = ack_marks_.find(p);
    if (by_step == ack_marks_.end()) continue;
    const auto marks = by_step->second.find(k);
    if (marks == by_step->second.end()) continue;
    for (const OutputId& m : marks->second) {
      if (recording_.output_topics().count(m.topic) == 0) continue;
      const auto it = newest_.find({m.writer, m.topic, m.key});
      if (it == newest_.end() || it->second < m.number)
        out.push_back(m.topic + " " + m.key + " seq " + std::to_string(m.number) + " from " + m.writer);
    }
  }
  return out;
}

bool ReplayCheck::recorded_outputs_arrived(std::uint64_t step) const {
  for (const auto& [id, o] : recording_.outputs())
    if (o.step == step && fresh_.count(id) == 0) return false;
  return true;
}

void ReplayCheck::finish(std::optional<std::uint64_t> awaited) {
  for (const auto& [id, o] : recording_.outputs()) {
    if (fresh_.count(id) != 0) continue;
    if (!awaited || o.step > *awaited) {
      if (o.step > last_awaited_) ++beyond_end_;
      continue;
    }
    Mismatch m;
    m.kind = Mismatch::Kind::kMissing;
    m.step = o.step;
    m.topic = id.topic;
    m.key = id.key;
    m.writer = id.writer;
    m.number = id.number;
    const DecodeResult r = recording_.decoders().decode(o.type_name, o.data.data(), o.data.size());
    m.recorded = r ? text(*r.value) : "(undecodable)";
    add(std::move(m));
  }
  std::stable_sort(mismatches_.begin(), mismatches_.end(),
                   [](const Mismatch& a, const Mismatch& b) { return a.step < b.step; });
  recorded_digest_ = awaited ? digest(recording_.outputs(), *awaited) : 0;
  fresh_digest_ = awaited ? digest(fresh_, *awaited) : 0;
}

}  // namespace fzm::logger
