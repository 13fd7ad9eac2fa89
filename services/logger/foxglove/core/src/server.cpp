#include "fzm/logger/foxglove/server.hpp"

#include <deque>
#include <mutex>
#include <set>
#include <thread>
#include <variant>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

namespace fzm::logger::foxglove {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

namespace {

// Whether a Sec-WebSocket-Protocol header (a comma-separated list) offers `name`.
bool offers(std::string_view header, std::string_view name) {
  while (!header.empty()) {
    const auto comma = header.find(',');
    auto item = header.substr(0, comma);
    while (!item.empty() && (item.front() == ' ' || item.front() == '\t')) item.remove_prefix(1);
    while (!item.empty() && (item.back() == ' ' || item.back() == '\t')) item.remove_suffix(1);
    if (item == name) return true;
    if (comma == std::string_view::npos) break;
    header.remove_prefix(comma + 1);
  }
  return false;
}

}  // namespace

class Session;

constexpr std::size_t kMaxClientMessage = 1U << 20U;

struct Server::Impl {
  ServerOptions options;
  std::vector<Channel> channels;
  FirstMessage first_message;
  asio::io_context io{1};
  tcp::acceptor acceptor{io};
  std::thread thread;
  std::set<std::shared_ptr<Session>> sessions;  // I/O thread only
  std::vector<std::atomic<int>> subscribers;    // per channel index: clients subscribed
  std::atomic<std::uint64_t> clients{0}, accepted{0}, rejected{0}, messages{0}, dropped{0}, complete{0},
      files{0};
  std::mutex stop_mutex;
  bool stopped = false;

  // Index of channel id `id` in `channels`, or -1.
  int index_of(std::uint32_t id) const {
    for (std::size_t i = 0; i < channels.size(); ++i)
      if (channels[i].id == id) return static_cast<int>(i);
    return -1;
  }
  void accept();
};

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, Server::Impl& server) : ws_(std::move(socket)), server_(server) {}

  void run() {
    auto self = shared_from_this();
    beast::get_lowest_layer(ws_).expires_after(std::chrono::seconds(10));
    http::async_read(ws_.next_layer(), buffer_, request_,
                     [self](beast::error_code ec, std::size_t) { self->on_request(ec); });
  }

  // Queues one frame; `data` frames are dropped when the queue is full.
  void send(std::shared_ptr<const std::string> frame, bool text, bool data) {
    if (!open_) return;
    if (data && queued_bytes_ + frame->size() > server_.options.client_queue_bytes) {
      ++server_.dropped;
      return;
    }
    if (data) ++server_.messages;
    queued_bytes_ += frame->size();
    queue_.push_back({std::move(frame), text});
    if (!writing_) write_next();
  }

  void deliver(std::uint32_t channel, std::uint64_t log_time_ns, const std::string& payload) {
    const auto sub = subscriptions_.for_channel(channel);
    if (!sub) return;
    send(std::make_shared<const std::string>(message_data_frame(
             *sub, log_time_ns, reinterpret_cast<const std::uint8_t*>(payload.data()), payload.size())),
         false, true);
  }

  void close() {
    if (!open_) return;
    open_ = false;
    for (const auto& c : server_.channels)
      if (subscriptions_.for_channel(c.id))
        --server_.subscribers[static_cast<std::size_t>(server_.index_of(c.id))];
    count_subscribed(-subscribed_);
    --server_.clients;
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ignored);
    server_.sessions.erase(shared_from_this());
  }

 private:
  struct Frame {
    std::shared_ptr<const std::string> bytes;
    bool text;
  };

  // Keeps stats().complete: the clients subscribed to every channel.
  void count_subscribed(int delta) {
    const bool was = subscribed_ > 0 && static_cast<std::size_t>(subscribed_) == server_.channels.size();
    subscribed_ += delta;
    const bool is = subscribed_ > 0 && static_cast<std::size_t>(subscribed_) == server_.channels.size();
    if (is && !was) ++server_.complete;
    if (was && !is) --server_.complete;
  }

  // A plain HTTP request: one of the served files, or why not; then close.
  void answer_http() {
    auto self = shared_from_this();
    const auto target = std::string(request_.target().substr(0, request_.target().find('?')));
    const auto file = server_.options.files.find(target);
    const bool get = request_.method() == http::verb::get;
    auto res = std::make_shared<http::response<http::string_body>>(
        get && file != server_.options.files.end() ? http::status::ok
        : get && !server_.options.files.empty()    ? http::status::not_found
                                                   : http::status::bad_request,
        request_.version());
    res->set(http::field::server, "fzm-foxglove");
    res->keep_alive(false);
    if (res->result() == http::status::ok) {
      res->set(http::field::content_type, file->second.content_type);
      res->set(http::field::cache_control, "no-store");
      res->body() = file->second.body;
      ++server_.files;
    } else {
      res->set(http::field::content_type, "text/plain");
      res->body() = std::string("fzm-foxglove speaks the WebSocket subprotocol ") + kSubprotocol +
                    (server_.options.files.empty() ? "" : "; its page is at /") + "\n";
    }
    res->prepare_payload();
    const bool served = res->result() == http::status::ok;
    http::async_write(ws_.next_layer(), *res, [self, res, served](beast::error_code, std::size_t) {
      if (served) return self->end_http();
      self->reject();
    });
  }

  void end_http() {
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ignored);
    server_.sessions.erase(shared_from_this());
  }

  void on_request(beast::error_code ec) {
    if (ec) return reject();
    if (!websocket::is_upgrade(request_)) return answer_http();
    if (!offers(std::string(request_[http::field::sec_websocket_protocol]), kSubprotocol)) {
      // Not a Foxglove client: an HTTP 400 that says why, then close.
      auto self = shared_from_this();
      auto res =
          std::make_shared<http::response<http::string_body>>(http::status::bad_request, request_.version());
      res->set(http::field::content_type, "text/plain");
      res->body() = std::string("fzm-foxglove speaks the WebSocket subprotocol ") + kSubprotocol + "\n";
      res->prepare_payload();
      http::async_write(ws_.next_layer(), *res,
                        [self, res](beast::error_code, std::size_t) { self->reject(); });
      return;
    }
    beast::get_lowest_layer(ws_).expires_never();
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    // Client messages are small JSON requests: a larger one is refused (the
    // connection closes) before it is buffered or parsed.
    ws_.read_message_max(kMaxClientMessage);
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, kSubprotocol);
      res.set(http::field::server, "fzm-foxglove");
    }));
    auto self = shared_from_this();
    ws_.async_accept(request_, [self](beast::error_code e) { self->on_accept(e); });
  }

  void reject() {
    ++server_.rejected;
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ignored);
    server_.sessions.erase(shared_from_this());
  }

  void on_accept(beast::error_code ec) {
    if (ec) return reject();
    open_ = true;
    ++server_.accepted;
    ++server_.clients;
    buffer_.consume(buffer_.size());
    send(std::make_shared<const std::string>(
             server_info_json(server_.options.name, server_.options.session_id, server_.options.metadata)),
         true, false);
    send(std::make_shared<const std::string>(advertise_json(server_.channels)), true, false);
    read_next();
  }

  void read_next() {
    auto self = shared_from_this();
    ws_.async_read(buffer_, [self](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec) return close();
    if (ws_.got_text()) {
      handle(beast::buffers_to_string(buffer_.data()));
    } else {
      status(StatusLevel::kWarning,
             "binary client messages are not supported (no clientPublish or services)");
    }
    buffer_.consume(buffer_.size());
    if (open_) read_next();
  }

  void status(StatusLevel level, const std::string& message) {
    send(std::make_shared<const std::string>(status_json(level, message)), true, false);
  }

  void handle(const std::string& text) {
    const auto message = parse_client_message(text);
    if (const auto* sub = std::get_if<SubscribeOp>(&message)) {
      std::vector<std::uint32_t> before;
      for (const auto& s : sub->subscriptions)
        if (!subscriptions_.for_channel(s.channel)) before.push_back(s.channel);
      for (const auto& e : subscriptions_.subscribe(*sub, server_.channels)) status(StatusLevel::kError, e);
      for (const auto channel : before) {
        const auto id = subscriptions_.for_channel(channel);
        if (!id) continue;
        ++server_.subscribers[static_cast<std::size_t>(server_.index_of(channel))];
        count_subscribed(1);
        if (server_.first_message) {
          if (auto first = server_.first_message(channel))
            send(std::make_shared<const std::string>(
                     message_data_frame(*id, static_cast<std::uint64_t>(now_ns()),
                                        reinterpret_cast<const std::uint8_t*>(first->data()), first->size())),
                 false, true);
        }
      }
    } else if (const auto* unsub = std::get_if<UnsubscribeOp>(&message)) {
      std::vector<std::uint32_t> channels;
      for (const auto& c : server_.channels)
        if (subscriptions_.for_channel(c.id)) channels.push_back(c.id);
      for (const auto& e : subscriptions_.unsubscribe(*unsub)) status(StatusLevel::kError, e);
      for (const auto channel : channels)
        if (!subscriptions_.for_channel(channel)) {
          --server_.subscribers[static_cast<std::size_t>(server_.index_of(channel))];
          count_subscribed(-1);
        }
    } else if (const auto* other = std::get_if<UnsupportedOp>(&message)) {
      status(StatusLevel::kWarning, "op \"" + other->op + "\" is not supported by fzm-foxglove");
    } else {
      status(StatusLevel::kError, std::get<MalformedMessage>(message).reason);
    }
  }

  static std::int64_t now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
  }

  void write_next() {
    writing_ = true;
    ws_.text(queue_.front().text);
    auto self = shared_from_this();
    ws_.async_write(asio::buffer(*queue_.front().bytes),
                    [self](beast::error_code ec, std::size_t) { self->on_write(ec); });
  }

  void on_write(beast::error_code ec) {
    writing_ = false;
    if (ec) return close();
    queued_bytes_ -= queue_.front().bytes->size();
    queue_.pop_front();
    if (!queue_.empty() && open_) write_next();
  }

  websocket::stream<beast::tcp_stream> ws_;
  Server::Impl& server_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
  std::deque<Frame> queue_;
  std::size_t queued_bytes_ = 0;
  bool writing_ = false;
  bool open_ = false;
  int subscribed_ = 0;  // channels this client is subscribed to
  Subscriptions subscriptions_;
};

void Server::Impl::accept() {
  acceptor.async_accept(io, [this](beast::error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted || !acceptor.is_open()) return;
    if (!ec) {
      auto session = std::make_shared<Session>(std::move(socket), *this);
      sessions.insert(session);
      session->run();
    }
    accept();
  });
}

Server::Server(ServerOptions options, std::vector<Channel> channels, FirstMessage first_message)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  impl_->channels = std::move(channels);
  impl_->first_message = std::move(first_message);
  impl_->subscribers = std::vector<std::atomic<int>>(impl_->channels.size());
  beast::error_code ec;
  const auto address = asio::ip::make_address(impl_->options.address, ec);
  if (ec)
    throw ServerError("--address '" + impl_->options.address + "': not an IP address (" + ec.message() + ")");
  const tcp::endpoint endpoint(address, impl_->options.port);
  auto& a = impl_->acceptor;
  const auto where = impl_->options.address + ":" + std::to_string(impl_->options.port);
  if (a.open(endpoint.protocol(), ec); ec)
    throw ServerError("cannot open a socket for " + where + ": " + ec.message());
  if (a.set_option(asio::socket_base::reuse_address(true), ec); ec)
    throw ServerError("cannot set SO_REUSEADDR on " + where + ": " + ec.message());
  if (a.bind(endpoint, ec); ec) throw ServerError("cannot bind " + where + ": " + ec.message());
  if (a.listen(asio::socket_base::max_listen_connections, ec); ec)
    throw ServerError("cannot listen on " + where + ": " + ec.message());
}

Server::~Server() {
  stop();
}

std::uint16_t Server::port() const {
  return impl_->acceptor.local_endpoint().port();
}
const std::vector<Channel>& Server::channels() const {
  return impl_->channels;
}

void Server::start() {
  impl_->accept();
  impl_->thread = std::thread([this] { impl_->io.run(); });
}

void Server::stop() {
  std::lock_guard lock(impl_->stop_mutex);
  if (impl_->stopped) return;
  impl_->stopped = true;
  asio::post(impl_->io, [this] {
    beast::error_code ignored;
    impl_->acceptor.close(ignored);
    auto sessions = impl_->sessions;  // close() erases from the set
    for (const auto& s : sessions) s->close();
    impl_->io.stop();
  });
  if (impl_->thread.joinable()) {
    impl_->thread.join();
  } else {
    impl_->io.run();  // never started: run the posted close here
  }
  impl_->sessions.clear();
}

void Server::publish(std::uint32_t channel, std::uint64_t log_time_ns,
                     std::shared_ptr<const std::string> payload) {
  const int index = impl_->index_of(channel);
  if (index < 0 || impl_->subscribers[static_cast<std::size_t>(index)] == 0) return;
  asio::post(impl_->io, [impl = impl_.get(), channel, log_time_ns, payload = std::move(payload)] {
    for (const auto& s : impl->sessions) s->deliver(channel, log_time_ns, *payload);
  });
}

bool Server::has_subscribers(std::uint32_t channel) const {
  const int index = impl_->index_of(channel);
  return index >= 0 && impl_->subscribers[static_cast<std::size_t>(index)] > 0;
}

ServerStats Server::stats() const {
  return {impl_->clients, impl_->accepted, impl_->rejected, impl_->messages,
          impl_->dropped, impl_->complete, impl_->files};
}

}  // namespace fzm::logger::foxglove
