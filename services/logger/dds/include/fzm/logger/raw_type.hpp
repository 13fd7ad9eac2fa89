#pragma once
// "Raw" type support: registered under a project type's name with the same
// key-ness (so endpoints match the real ones), it moves the serialized CDR
// bytes, encapsulation header included, in and out unchanged. The logger
// records and replays with it; nothing is decoded on the hot path.

#include <cstdint>
#include <memory>
#include <vector>

#include <fastdds/dds/topic/TopicDataType.hpp>

namespace fzm::logger {

struct RawSample {
  std::vector<std::uint8_t> bytes;
};

class RawPubSubType : public eprosima::fastdds::dds::TopicDataType {
 public:
  // Takes name, maximum size and key-ness from `real` (the generated type
  // support), which it keeps to compute instance keys when asked.
  explicit RawPubSubType(std::unique_ptr<eprosima::fastdds::dds::TopicDataType> real);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override;

 private:
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> real_;
};

}  // namespace fzm::logger
