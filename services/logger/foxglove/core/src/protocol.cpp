#include "fzm/logger/foxglove/protocol.hpp"

#include <yaml-cpp/yaml.h>

#include "fzm/config/json.hpp"

namespace fzm::logger::foxglove {

using config::json_string;

std::string server_info_json(const std::string& name, const std::string& session_id,
                             const std::map<std::string, std::string>& metadata) {
  // No optional capability: the bridge only streams (no client publishing,
  // parameters, services or time messages).
  std::string s = "{\"op\":\"serverInfo\",\"name\":" + json_string(name) +
                  ",\"capabilities\":[],\"supportedEncodings\":[],\"metadata\":{";
  bool first = true;
  for (const auto& [k, v] : metadata) {
    s += (first ? "" : ",") + json_string(k) + ":" + json_string(v);
    first = false;
  }
  return s + "},\"sessionId\":" + json_string(session_id) + "}";
}

std::string advertise_json(const std::vector<Channel>& channels) {
  std::string s = "{\"op\":\"advertise\",\"channels\":[";
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const auto& c = channels[i];
    s += (i == 0 ? "{" : ",{");
    s += "\"id\":" + std::to_string(c.id) + ",\"topic\":" + json_string(c.topic) +
         ",\"encoding\":" + json_string(c.encoding) + ",\"schemaName\":" + json_string(c.schema_name) +
         ",\"schema\":" + json_string(c.schema) + ",\"schemaEncoding\":" + json_string(c.schema_encoding) +
         "}";
  }
  return s + "]}";
}

std::string status_json(StatusLevel level, const std::string& message) {
  return "{\"op\":\"status\",\"level\":" + std::to_string(static_cast<int>(level)) +
         ",\"message\":" + json_string(message) + "}";
}

std::string message_data_frame(std::uint32_t subscription, std::uint64_t log_time_ns,
                               const std::uint8_t* data, std::size_t size) {
  std::string f;
  f.reserve(13 + size);
  f.push_back(static_cast<char>(0x01));
  for (int i = 0; i < 4; ++i) f.push_back(static_cast<char>((subscription >> (8 * i)) & 0xff));
  for (int i = 0; i < 8; ++i) f.push_back(static_cast<char>((log_time_ns >> (8 * i)) & 0xff));
  f.append(reinterpret_cast<const char*>(data), size);
  return f;
}

namespace {

// A JSON number that must be a non-negative integer within uint32.
std::optional<std::uint32_t> id_of(const YAML::Node& n) {
  if (!n || !n.IsScalar()) return std::nullopt;
  const auto& text = n.Scalar();
  if (text.empty() || text.size() > 10 || text.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  const auto v = std::stoull(text);
  if (v > 0xffffffffULL) return std::nullopt;
  return static_cast<std::uint32_t>(v);
}

}  // namespace

ClientMessage parse_client_message(std::string_view text) {
  // The project reads JSON with yaml-cpp (common/config/json.hpp). A JSON
  // text is a flow-style YAML document, so it parses as one; anything that
  // is not a mapping with a string `op` is malformed.
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    return MalformedMessage{std::string("not JSON: ") + e.what()};
  }
  if (!root.IsMap()) return MalformedMessage{"not a JSON object"};
  const auto op_node = root["op"];
  if (!op_node || !op_node.IsScalar()) return MalformedMessage{"no \"op\""};
  const std::string op = op_node.Scalar();
  if (op == "subscribe") {
    const auto subs = root["subscriptions"];
    if (!subs || !subs.IsSequence()) return MalformedMessage{"subscribe: no \"subscriptions\" array"};
    SubscribeOp out;
    for (const auto& s : subs) {
      if (!s.IsMap()) return MalformedMessage{"subscribe: an entry is not an object"};
      const auto id = id_of(s["id"]);
      const auto channel = id_of(s["channelId"]);
      if (!id || !channel) return MalformedMessage{"subscribe: \"id\" and \"channelId\" must be uint32"};
      out.subscriptions.push_back({*id, *channel});
    }
    return out;
  }
  if (op == "unsubscribe") {
    const auto ids = root["subscriptionIds"];
    if (!ids || !ids.IsSequence()) return MalformedMessage{"unsubscribe: no \"subscriptionIds\" array"};
    UnsubscribeOp out;
    for (const auto& n : ids) {
      const auto id = id_of(n);
      if (!id) return MalformedMessage{"unsubscribe: ids must be uint32"};
      out.ids.push_back(*id);
    }
    return out;
  }
  return UnsupportedOp{op};
}

std::vector<std::string> Subscriptions::subscribe(const SubscribeOp& op,
                                                  const std::vector<Channel>& channels) {
  std::vector<std::string> errors;
  for (const auto& s : op.subscriptions) {
    bool known = false;
    for (const auto& c : channels) known = known || c.id == s.channel;
    if (!known) {
      errors.push_back("subscribe: no channel " + std::to_string(s.channel));
    } else if (by_id_.count(s.id) != 0) {
      errors.push_back("subscribe: subscription id " + std::to_string(s.id) + " is in use");
    } else if (by_channel_.count(s.channel) != 0) {
      errors.push_back("subscribe: channel " + std::to_string(s.channel) + " is already subscribed");
    } else {
      by_id_[s.id] = s.channel;
      by_channel_[s.channel] = s.id;
    }
  }
  return errors;
}

std::vector<std::string> Subscriptions::unsubscribe(const UnsubscribeOp& op) {
  std::vector<std::string> errors;
  for (const auto id : op.ids) {
    const auto it = by_id_.find(id);
    if (it == by_id_.end()) {
      errors.push_back("unsubscribe: no subscription " + std::to_string(id));
      continue;
    }
    by_channel_.erase(it->second);
    by_id_.erase(it);
  }
  return errors;
}

std::optional<std::uint32_t> Subscriptions::for_channel(std::uint32_t channel) const {
  const auto it = by_channel_.find(channel);
  if (it == by_channel_.end()) return std::nullopt;
  return it->second;
}

}  // namespace fzm::logger::foxglove
