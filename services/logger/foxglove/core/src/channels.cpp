#include "fzm/logger/foxglove/channels.hpp"

#include <stdexcept>

#include "fzm/logger/foxglove/scene.hpp"

namespace fzm::logger::foxglove {

ChannelTable channel_table(const std::vector<TopicInfo>& topics, const std::vector<TypeInfo>& types) {
  ChannelTable t;
  for (std::size_t i = 0; i < topics.size(); ++i) {
    const TypeInfo* type = nullptr;
    for (const auto& ty : types)
      if (ty.name == topics[i].type_name) type = &ty;
    if (type == nullptr) throw std::invalid_argument("no IDL for type " + topics[i].type_name);
    t.channels.push_back(
        {ChannelTable::topic_channel(i), topics[i].name, "cdr", type->name, type->idl_text, "omgidl"});
  }
  t.scene = ChannelTable::topic_channel(topics.size());
  t.scan = t.scene + 1;
  t.channels.push_back(
      {t.scene, kSceneTopic, "json", "foxglove.SceneUpdate", scene_update_schema(), "jsonschema"});
  t.channels.push_back(
      {t.scan, kScanTopic, "json", "foxglove.PointCloud", point_cloud_schema(), "jsonschema"});
  return t;
}

}  // namespace fzm::logger::foxglove
