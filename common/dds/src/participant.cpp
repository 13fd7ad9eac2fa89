#include "fzm/dds/participant.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <thread>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <spdlog/spdlog.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>

#include "fzm/dds/discovery.hpp"
#include "fzm/dds/domain.hpp"
#include "fzm/dds/profile.hpp"
#include "fzm/dds/shm_ports.hpp"

namespace fzm::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

eprosima::fastrtps::Duration_t seconds(double s) {
  const auto whole = static_cast<std::int32_t>(s);
  return eprosima::fastrtps::Duration_t(whole, static_cast<std::uint32_t>((s - whole) * 1e9));
}

// The built-in transport: shared memory, and UDPv4 restricted to loopback.
// Starting from a default-constructed QoS and switching the builtin
// transports off means no environment variable or default XML profile can
// add a transport that sends on another interface.
fdds::DomainParticipantQos loopback_qos(const std::string& name) {
  fdds::DomainParticipantQos qos;
  qos.name(name);
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.clear();
  auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  qos.transport().user_transports.push_back(shm);
  qos.transport().user_transports.push_back(udp);
  // A crashed peer is forgotten within seconds rather than the default 20 s.
  qos.wire_protocol().builtin.discovery_config.leaseDuration = seconds(4.0);
  qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod = seconds(1.0);
  return qos;
}

// The participant profile a file means when none is named: the one marked
// is_default_profile="true", else the first. Empty when it has none.
std::string default_participant_profile(const std::string& xml) {
  std::string first;
  for (std::size_t at = xml.find("<participant"); at != std::string::npos;
       at = xml.find("<participant", at + 1)) {
    const std::size_t end = xml.find('>', at);
    const std::string tag = xml.substr(at, end == std::string::npos ? std::string::npos : end - at);
    const std::size_t name = tag.find("profile_name=\"");
    if (name == std::string::npos) continue;
    const std::size_t from = name + 14;
    const std::string profile = tag.substr(from, tag.find('"', from) - from);
    if (tag.find("is_default_profile=\"true\"") != std::string::npos) return profile;
    if (first.empty()) first = profile;
  }
  return first;
}

// Fast DDS's log for a secured process: its errors, and the security
// plugins' warnings -- where a refused certificate is reported ("certificate
// has expired", "unable to get local issuer certificate") -- through spdlog.
// Fast DDS's default shows errors only, and a refusal is a warning.
class SecurityLog : public eprosima::fastdds::dds::LogConsumer {
 public:
  void Consume(const eprosima::fastdds::dds::Log::Entry& entry) override {
    using eprosima::fastdds::dds::Log;
    const std::string category = entry.context.category != nullptr ? entry.context.category : "";
    if (entry.kind == Log::Kind::Error) {
      spdlog::error("Fast DDS [{}]: {}", category, entry.message);
    } else if (entry.kind == Log::Kind::Warning && category.rfind("SECURITY", 0) == 0 &&
               entry.message.rfind("No key material yet", 0) !=
                   0) {  // a handshake in progress, not a refusal
      spdlog::warn("Fast DDS [{}]: {}", category, entry.message);
    }
  }
};

// A profile with DDS Security (dds.sec.* properties): every file it names
// must exist -- Fast DDS would only say the participant cannot be created --
// and the security log is turned on (once per process).
void prepare_security(const fdds::DomainParticipantQos& qos, const std::string& profile_file) {
  bool secure = false;
  for (const auto& property : qos.properties().properties()) {
    if (property.name().rfind("dds.sec.", 0) != 0) continue;
    secure = true;
    if (property.value().rfind("file:", 0) != 0) continue;
    std::string path = property.value().substr(5);
    if (path.rfind("//", 0) == 0) path = path.substr(2);
    if (!std::filesystem::is_regular_file(path)) {
      throw DdsError("DDS Security: " + property.name() + " is '" + path + "', which is missing (profile '" +
                     profile_file + "'; `fzm security init` writes these files: docs/deploy.md)");
    }
  }
  if (!secure) return;
  static std::once_flag once;
  std::call_once(once, [] {
    using eprosima::fastdds::dds::Log;
    Log::ClearConsumers();
    Log::RegisterConsumer(std::make_unique<SecurityLog>());
    Log::SetVerbosity(Log::Kind::Warning);
  });
}

bool secured(const fdds::DomainParticipantQos& qos) {
  const auto& properties = qos.properties().properties();
  return std::any_of(properties.begin(), properties.end(),
                     [](const auto& p) { return p.name() == "dds.sec.auth.plugin"; });
}

fdds::DomainParticipantQos profile_qos(const ParticipantOptions& options) {
  std::ifstream in(options.profile_file);
  if (!in) throw DdsError("cannot read Fast DDS profile file '" + options.profile_file + "'");
  const std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string xml;
  try {
    xml = expand_variables(raw, environment());
  } catch (const ProfileError& e) {
    throw DdsError("Fast DDS profile file '" + options.profile_file + "': " + e.what());
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  {
    // Each text once per process: Fast DDS refuses a profile name twice.
    static std::mutex mutex;
    static std::set<std::string> loaded;
    std::lock_guard lock(mutex);
    if (!loaded.contains(xml)) {
      if (factory->load_XML_profiles_string(xml.c_str(), xml.size()) != ReturnCode_t::RETCODE_OK) {
        throw DdsError("Fast DDS refused the profile file '" + options.profile_file + "' (its log says why)");
      }
      loaded.insert(xml);
    }
  }
  const std::string profile =
      options.profile_name.empty() ? default_participant_profile(xml) : options.profile_name;
  if (profile.empty()) throw DdsError("no <participant profile_name=...> in '" + options.profile_file + "'");
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("profile '" + profile + "' not found in '" + options.profile_file + "'");
  }
  qos.name(options.name);
  prepare_security(qos, options.profile_file);
  return qos;
}

template <class Status>
void count_lost(std::atomic<std::uint64_t>& counter, const Status& status) {
  counter.store(static_cast<std::uint64_t>(status.total_count));
}

void call_hook(const std::function<void()>& hook, const char* what) {
  if (!hook) return;
  try {
    hook();
  } catch (const std::exception& e) {
    spdlog::error("{} hook threw: {}", what, e.what());
  }
}

}  // namespace

Participant::Participant(const ParticipantOptions& options)
    : domain_id_(resolve_domain_id(options.domain_id)),
      name_(options.name),
      loopback_only_(options.profile_file.empty()) {
  auto qos = options.profile_file.empty() ? loopback_qos(options.name) : profile_qos(options);
  if (qos.wire_protocol().participant_id < 0) {
    // Never on a port a killed process left behind (shm_ports.hpp).
    const auto& port = qos.wire_protocol().port;
    const PortParameters ports{port.portBase, port.domainIDGain, port.participantIDGain, port.offsetd1,
                               port.offsetd3};
    if (const auto id = unused_shm_participant_id(static_cast<std::uint32_t>(domain_id_), ports)) {
      qos.wire_protocol().participant_id = static_cast<std::int32_t>(*id);
      spdlog::debug("dds: participant '{}' on domain {} takes participant id {}", name_, domain_id_, *id);
    }
  }
  // Which process a participant is, for the tools that show the domain.
  qos.properties().properties().emplace_back(kPidProperty, std::to_string(::getpid()), true);
  if (const bool warn_on_drop = secured(qos); options.discovery != nullptr || warn_on_drop) {
    discovery_ = std::make_unique<DiscoveryListener>(options.discovery, warn_on_drop);
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Discovery callbacks come whatever the mask; no status is taken from the
  // endpoints' own listeners.
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain_id_), qos, discovery_.get(),
                                             fdds::StatusMask::none());
  if (participant_ == nullptr) {
    throw DdsError("cannot create DDS participant '" + name_ + "' on domain " + std::to_string(domain_id_));
  }
  if (options.discovery != nullptr) {
    GuidPrefix self{};
    std::copy_n(participant_->guid().guidPrefix.value, self.size(), self.begin());
    options.discovery->ignore(self);
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    factory->delete_participant(participant_);
    throw DdsError("cannot create publisher/subscriber for '" + name_ + "'");
  }
}

Participant::~Participant() {
  // Writers and readers are owned by their wrappers, which must be gone by
  // now; delete whatever is left (topics, publisher, subscriber).
  participant_->delete_contained_entities();
  participant_->set_listener(nullptr);
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic& Participant::topic(const TopicSpec& spec, fdds::TypeSupport type) {
  std::lock_guard lock(topics_mutex_);
  if (auto it = topics_.find(spec.name); it != topics_.end()) return *it->second;
  if (participant_->find_type(type.get_type_name()).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("cannot register type " + type.get_type_name());
    }
  }
  auto* topic = participant_->create_topic(std::string(spec.name), type.get_type_name(), topic_qos(spec.qos));
  if (topic == nullptr) throw DdsError("cannot create topic " + std::string(spec.name));
  topics_.emplace(std::string(spec.name), topic);
  return *topic;
}

// ---------------------------------------------------------------- writers

class WriterBase::Listener : public fdds::DataWriterListener {
 public:
  Listener(WriterEvents& events, EventHooks hooks) : events_(events), hooks_(std::move(hooks)) {}
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    // The peer set first: a thread that sees the count sees the peer too.
    eprosima::fastrtps::rtps::GUID_t guid;
    eprosima::fastrtps::rtps::iHandle2GUID(guid, s.last_subscription_handle);
    Guid peer{};
    std::memcpy(peer.data(), guid.guidPrefix.value, 12);
    std::memcpy(peer.data() + 12, guid.entityId.value, 4);
    events_.readers.update(peer, s.current_count_change);
    events_.matched.store(static_cast<std::size_t>(s.current_count));
  }
  void on_offered_deadline_missed(fdds::DataWriter*, const fdds::OfferedDeadlineMissedStatus& s) override {
    count_lost(events_.deadline_missed, s);
    call_hook(hooks_.on_deadline_missed, "deadline-missed");
  }
  void on_liveliness_lost(fdds::DataWriter*, const fdds::LivelinessLostStatus& s) override {
    count_lost(events_.liveliness_lost, s);
    call_hook(hooks_.on_liveliness_lost, "liveliness-lost");
  }
  void on_offered_incompatible_qos(fdds::DataWriter* w,
                                   const fdds::OfferedIncompatibleQosStatus& s) override {
    count_lost(events_.incompatible_qos, s);
    events_.last_incompatible_policy.store(static_cast<std::uint32_t>(s.last_policy_id));
    spdlog::warn("writer on {}: a reader requested incompatible QoS ({}; fzm status --endpoints says whose)",
                 w->get_topic()->get_name(), qos_policy_name(s.last_policy_id));
  }

 private:
  WriterEvents& events_;
  EventHooks hooks_;
};

// Fast DDS 2.9's StatefulWriter destructor hands the history's samples back
// to the pool one at a time, each under the writer's lock, while the
// writer's periodic heartbeat (2 ms here while a reader has not acknowledged,
// qos.cpp) is still scheduled. A heartbeat that runs between two hand-backs
// walks a history whose next sample is already recycled (sequence number
// reset) and adds a gap for every number up to it: 2^64 of them, under the
// lock the destructor waits on. A reader that died, still matched until its
// lease runs out, never acknowledges, so this caught a service stopped after
// its peer was killed (Fixture.WriterBesideADeadReaderIsDeletedInTime).
// clear_history() takes the samples out under the lock in one go, leaving
// the destructor nothing to hand back; the samples were already sent, and a
// deleted writer could not have repaired a loss either.
void Participant::delete_writer(fdds::DataWriter* writer) {
  if (writer == nullptr) return;
  std::size_t removed = 0;
  writer->clear_history(&removed);  // RETCODE_ERROR when it was empty
  publisher_->delete_datawriter(writer);
}

WriterBase::WriterBase(Participant& participant, fdds::Topic& topic, const QosSpec& qos,
                       const EndpointOptions& options)
    : participant_(participant), listener_(std::make_unique<Listener>(events_, options.hooks)) {
  QosSpec effective = qos;
  if (options.deadline) effective.deadline = *options.deadline;
  if (options.depth) effective.depth = *options.depth;
  if (options.transient_local) effective.transient_local = *options.transient_local;
  writer_ = participant_.publisher().create_datawriter(&topic, writer_qos(effective, keyed_of(topic)),
                                                       listener_.get(), fdds::StatusMask::all());
  if (writer_ == nullptr) throw DdsError("cannot create writer on " + topic.get_name());
}

WriterBase::~WriterBase() {
  writer_->set_listener(nullptr);
  participant_.delete_writer(writer_);
}

bool WriterBase::write_erased(void* sample) {
  return writer_->write(sample);
}

bool WriterBase::wait_for_matched(std::size_t count, std::chrono::milliseconds timeout) const {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (events_.matched.load() < count) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// ---------------------------------------------------------------- readers

class ReaderBase::Listener : public fdds::DataReaderListener {
 public:
  Listener(ReaderBase& owner, EventHooks hooks) : owner_(owner), hooks_(std::move(hooks)) {}
  void on_data_available(fdds::DataReader* reader) override {
    try {
      owner_.on_data(*reader);
    } catch (const std::exception& e) {
      spdlog::error("reader on {}: sample handler threw: {}", reader->get_topicdescription()->get_name(),
                    e.what());
    }
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    owner_.events_.matched.store(static_cast<std::size_t>(s.current_count));
  }
  void on_requested_deadline_missed(fdds::DataReader*,
                                    const fdds::RequestedDeadlineMissedStatus& s) override {
    count_lost(owner_.events_.deadline_missed, s);
    call_hook(hooks_.on_deadline_missed, "deadline-missed");
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    owner_.events_.alive_writers.store(s.alive_count);
    if (s.not_alive_count_change > 0) {
      owner_.events_.liveliness_lost.fetch_add(static_cast<std::uint64_t>(s.not_alive_count_change));
      call_hook(hooks_.on_liveliness_lost, "liveliness-lost");
    }
  }
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) override {
    count_lost(owner_.events_.samples_lost, s);
    if (hooks_.on_sample_lost) {
      try {
        hooks_.on_sample_lost(static_cast<std::uint64_t>(s.total_count));
      } catch (const std::exception& e) {
        spdlog::error("sample-lost hook threw: {}", e.what());
      }
    }
  }
  void on_sample_rejected(fdds::DataReader*, const fdds::SampleRejectedStatus& s) override {
    count_lost(owner_.events_.samples_rejected, s);
    if (s.last_reason != fdds::REJECTED_BY_INSTANCES_LIMIT || s.total_count_change <= 0) return;
    const auto total =
        owner_.events_.instance_limit_drops.fetch_add(static_cast<std::uint64_t>(s.total_count_change)) +
        static_cast<std::uint64_t>(s.total_count_change);
    if (hooks_.on_instance_limit_drop) {
      try {
        hooks_.on_instance_limit_drop(total);
      } catch (const std::exception& e) {
        spdlog::error("instance-limit hook threw: {}", e.what());
      }
    }
  }
  void on_requested_incompatible_qos(fdds::DataReader* r,
                                     const fdds::RequestedIncompatibleQosStatus& s) override {
    count_lost(owner_.events_.incompatible_qos, s);
    owner_.events_.last_incompatible_policy.store(static_cast<std::uint32_t>(s.last_policy_id));
    spdlog::warn("reader on {}: a writer offers incompatible QoS ({}; fzm status --endpoints says whose)",
                 r->get_topicdescription()->get_name(), qos_policy_name(s.last_policy_id));
  }

 private:
  ReaderBase& owner_;
  EventHooks hooks_;
};

ReaderBase::ReaderBase(Participant& participant, fdds::Topic& topic, const QosSpec&,
                       const EndpointOptions& options)
    : participant_(participant), topic_(topic), listener_(std::make_unique<Listener>(*this, options.hooks)) {}

void ReaderBase::start(const QosSpec& qos, const EndpointOptions& options) {
  QosSpec effective = qos;
  if (options.deadline) effective.deadline = *options.deadline;
  if (options.depth) effective.depth = *options.depth;
  if (options.transient_local) effective.transient_local = *options.transient_local;
  auto native_qos = reader_qos(effective, keyed_of(topic_));
  if (options.max_samples_per_read) {
    native_qos.reader_resource_limits().max_samples_per_read = *options.max_samples_per_read;
  }
  if (options.heartbeat_response_delay && effective.reliable) {
    const auto ms = options.heartbeat_response_delay->count();
    native_qos.reliable_reader_qos().times.heartbeatResponseDelay = eprosima::fastrtps::Duration_t(
        static_cast<std::int32_t>(ms / 1000), static_cast<std::uint32_t>((ms % 1000) * 1'000'000));
  }
  reader_ = participant_.subscriber().create_datareader(&topic_, native_qos, listener_.get(),
                                                        fdds::StatusMask::all());
  if (reader_ == nullptr) throw DdsError("cannot create reader on " + topic_.get_name());
}

void ReaderBase::stop() {
  if (reader_ == nullptr) return;
  reader_->set_listener(nullptr);
  participant_.subscriber().delete_datareader(reader_);
  reader_ = nullptr;
}

ReaderBase::~ReaderBase() {
  stop();
}

bool ReaderBase::wait_for_matched(std::size_t count, std::chrono::milliseconds timeout) const {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (events_.matched.load() < count) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

SampleMeta ReaderBase::meta_of(const fdds::SampleInfo& info) {
  SampleMeta meta;
  meta.source_timestamp_ns = info.source_timestamp.to_ns();
  meta.reception_timestamp_ns = info.reception_timestamp.to_ns();
  const auto& guid = info.sample_identity.writer_guid();
  std::memcpy(meta.writer_guid.data(), guid.guidPrefix.value, 12);
  std::memcpy(meta.writer_guid.data() + 12, guid.entityId.value, 4);
  meta.sequence_number = info.sample_identity.sequence_number().to64long();
  return meta;
}

}  // namespace fzm::dds
