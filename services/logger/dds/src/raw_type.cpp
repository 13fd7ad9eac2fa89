#include "fzm/logger/raw_type.hpp"

#include <cstring>

namespace fzm::logger {

using eprosima::fastrtps::rtps::SerializedPayload_t;

RawPubSubType::RawPubSubType(std::unique_ptr<eprosima::fastdds::dds::TopicDataType> real)
    : real_(std::move(real)) {
  setName(real_->getName());
  m_typeSize = real_->m_typeSize;
  m_isGetKeyDefined = real_->m_isGetKeyDefined;
}

bool RawPubSubType::serialize(void* data, SerializedPayload_t* payload) {
  const auto& bytes = static_cast<RawSample*>(data)->bytes;
  if (bytes.size() < 4 || bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, bytes.data(), bytes.size());
  payload->length = static_cast<std::uint32_t>(bytes.size());
  payload->encapsulation = bytes[1] == 0 ? CDR_BE : CDR_LE;
  return true;
}

bool RawPubSubType::deserialize(SerializedPayload_t* payload, void* data) {
  static_cast<RawSample*>(data)->bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<std::uint32_t()> RawPubSubType::getSerializedSizeProvider(void* data) {
  const auto size = static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size());
  return [size] { return size; };
}

void* RawPubSubType::createData() {
  return new RawSample();
}

void RawPubSubType::deleteData(void* data) {
  delete static_cast<RawSample*>(data);
}

bool RawPubSubType::getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) {
  if (!m_isGetKeyDefined) return false;
  // Only asked for when a writer sent no key hash (or on the write side):
  // decode through the generated type once and let it compute the key.
  const auto& bytes = static_cast<RawSample*>(data)->bytes;
  SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  void* sample = real_->createData();
  const bool ok = real_->deserialize(&payload, sample) && real_->getKey(sample, handle, force_md5);
  real_->deleteData(sample);
  return ok;
}

}  // namespace fzm::logger
