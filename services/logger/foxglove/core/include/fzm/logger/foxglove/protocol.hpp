#pragma once
// The Foxglove WebSocket protocol (subprotocol `foxglove.websocket.v1`) as
// far as fzm-foxglove speaks it, without sockets: the JSON messages the
// server sends (serverInfo, advertise, status), the client messages it
// understands (subscribe, unsubscribe), the binary Message Data frame, and
// one client's subscription table. Integers in binary frames are
// little-endian (the protocol's rule). docs/foxglove.md.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace fzm::logger::foxglove {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

// One advertised channel. For the catalogue's topics: encoding "cdr",
// schemaEncoding "omgidl", schema = the type's self-contained IDL (the same
// choices as the MCAP export); for the scene: "json" with a JSON Schema.
struct Channel {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;
  std::string schema_name;
  std::string schema;
  std::string schema_encoding;
};

std::string server_info_json(const std::string& name, const std::string& session_id,
                             const std::map<std::string, std::string>& metadata = {});
std::string advertise_json(const std::vector<Channel>& channels);
enum class StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };
std::string status_json(StatusLevel level, const std::string& message);

// Binary Message Data: opcode 0x01, uint32 subscription id, uint64 log time
// (ns), the payload as it is.
std::string message_data_frame(std::uint32_t subscription, std::uint64_t log_time_ns,
                               const std::uint8_t* data, std::size_t size);

struct Subscription {
  std::uint32_t id = 0;
  std::uint32_t channel = 0;
};
struct SubscribeOp {
  std::vector<Subscription> subscriptions;
};
struct UnsubscribeOp {
  std::vector<std::uint32_t> ids;
};
// An op this server does not implement (its name), or a message that is
// not a protocol message (the reason).
struct UnsupportedOp {
  std::string op;
};
struct MalformedMessage {
  std::string reason;
};
using ClientMessage = std::variant<SubscribeOp, UnsubscribeOp, UnsupportedOp, MalformedMessage>;

// Parses one text frame a client sent. Never throws.
ClientMessage parse_client_message(std::string_view text);

// One client's subscriptions: client-chosen ids onto channel ids. A client
// may hold one subscription per channel and may not reuse a live id.
class Subscriptions {
 public:
  // Applies `op`; returns one error text per refused entry (unknown
  // channel, id in use, channel already subscribed).
  std::vector<std::string> subscribe(const SubscribeOp& op, const std::vector<Channel>& channels);
  std::vector<std::string> unsubscribe(const UnsubscribeOp& op);
  // The client's subscription id for `channel`, if it is subscribed.
  std::optional<std::uint32_t> for_channel(std::uint32_t channel) const;
  std::size_t size() const { return by_id_.size(); }

 private:
  std::map<std::uint32_t, std::uint32_t> by_id_;       // subscription -> channel
  std::map<std::uint32_t, std::uint32_t> by_channel_;  // channel -> subscription
};

}  // namespace fzm::logger::foxglove
