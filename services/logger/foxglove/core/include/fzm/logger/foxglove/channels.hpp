#pragma once
// fzm-foxglove's channel table, without DDS: channel i+1 is the catalogue's
// topic i (encoding "cdr", schema encoding "omgidl", schema = the type's
// self-contained IDL: the MCAP export's choices, so Foxglove decodes a live
// sample as it decodes an exported one), then the scene channels (JSON with
// the JSON Schemas of @foxglove/schemas, schemas/ beside this library).

#include <cstdint>
#include <vector>

#include "fzm/logger/foxglove/protocol.hpp"
#include "fzm/logger/store.hpp"

namespace fzm::logger::foxglove {

struct ChannelTable {
  std::vector<Channel> channels;
  std::uint32_t scene = 0;  // the foxglove.SceneUpdate channel's id
  std::uint32_t scan = 0;   // the foxglove.PointCloud channel's id
  // The channel of catalogue topic `index` (in `topics`' order).
  static std::uint32_t topic_channel(std::size_t index) { return static_cast<std::uint32_t>(index + 1); }
};

// `topics` with their types' records (types_for(topics)). Throws
// std::invalid_argument when a topic's type has no record.
ChannelTable channel_table(const std::vector<TopicInfo>& topics, const std::vector<TypeInfo>& types);

// The JSON Schemas the scene channels advertise (@foxglove/schemas 2.1.0,
// MIT licence; tests/foxglove keeps them equal to the package's).
const char* scene_update_schema();
const char* point_cloud_schema();

}  // namespace fzm::logger::foxglove
