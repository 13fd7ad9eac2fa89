#pragma once
// fzm-foxglove's WebSocket server (Boost.Beast over Boost.Asio, one I/O
// thread), with no DDS: it accepts clients that ask for
// `foxglove.websocket.v1`, greets each with serverInfo and one advertise of
// every channel, keeps each client's subscriptions, and forwards what
// publish() is given to the clients subscribed to that channel.
//
// Threads: the constructor binds; start() runs the I/O thread; publish(),
// has_subscribers() and stats() may be called from any thread (publish
// posts to the I/O thread, which alone touches the clients). A client whose
// unsent data pass `client_queue_bytes` loses message data (counted in
// stats().dropped) rather than growing memory; its control messages are
// always queued.
//
// Plain HTTP: a GET (no WebSocket upgrade) of one of `files` is answered
// with that file, then the connection closes; any other plain request gets
// HTTP 400 (404 for a GET of a path not served). The page served at `/`
// (docs/foxglove.md, "The page") is such a file.

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fzm/logger/foxglove/protocol.hpp"

namespace fzm::logger::foxglove {

// The address cannot be parsed or bound; the message names it.
class ServerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file served over plain HTTP GET.
struct StaticFile {
  std::string content_type;  // e.g. "text/html; charset=utf-8"
  std::string body;
};

struct ServerOptions {
  std::string address = "127.0.0.1";  // the loopback interface only, unless asked otherwise
  std::uint16_t port = 8765;          // Foxglove's default; 0: any free port (see port())
  std::string name = "fzm-foxglove";  // serverInfo's name
  std::string session_id;             // serverInfo's sessionId
  std::map<std::string, std::string> metadata;
  std::size_t client_queue_bytes = 32U << 20U;
  std::map<std::string, StaticFile> files;  // by request path ("/", "/app.js"); none: no page
};

struct ServerStats {
  std::uint64_t clients = 0;   // connected now
  std::uint64_t accepted = 0;  // handshakes completed since start
  std::uint64_t rejected = 0;  // connections refused (no upgrade, wrong subprotocol)
  std::uint64_t messages = 0;  // message data frames queued to clients
  std::uint64_t dropped = 0;   // message data frames dropped (a client's queue was full)
  std::uint64_t complete = 0;  // connected clients subscribed to every channel now
  std::uint64_t files = 0;     // plain HTTP GETs answered with a file
};

class Server {
 public:
  // Called on the I/O thread when a client subscribes to `channel`: what to
  // send it at once on that subscription (a scene's current state), if any.
  using FirstMessage = std::function<std::optional<std::string>(std::uint32_t channel)>;

  // Binds and listens; throws ServerError.
  Server(ServerOptions options, std::vector<Channel> channels, FirstMessage first_message = {});
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  std::uint16_t port() const;
  const std::vector<Channel>& channels() const;
  void start();
  void stop();  // idempotent; the destructor calls it

  // Forwards one payload to every client subscribed to `channel`.
  void publish(std::uint32_t channel, std::uint64_t log_time_ns, std::shared_ptr<const std::string> payload);
  bool has_subscribers(std::uint32_t channel) const;
  ServerStats stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace fzm::logger::foxglove
