// The only file that sees websocketpp and asio (C++17, see live_server.h).
#include "io/view/live_server.h"

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <atomic>
#include <chrono>
#include <future>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>

namespace cfswarm {
namespace {

using WsServer = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;

// How often the server thread looks for a new frame: well under a 30 Hz frame period.
constexpr auto kPollPeriod = std::chrono::milliseconds(4);

bool SameHandle(const Handle& a, const Handle& b) {
  return !a.owner_before(b) && !b.owner_before(a);
}

}  // namespace

struct LiveServer::Impl {
  WsServer server;
  std::string page;
  int send_buffer_bytes = 0;
  int port = 0;
  std::thread thread;
  std::promise<void> finished;
  std::unique_ptr<asio::steady_timer> timer;

  // The one-frame slot shared with the simulation thread, which only ever try-locks it.
  mutable std::mutex slot_mutex;
  std::shared_ptr<const std::string> slot;
  std::uint64_t slot_sequence = 0;
  std::atomic<std::uint64_t> busy{0};

  std::mutex hello_mutex;
  std::string hello_in;
  std::atomic<bool> has_hello{false};

  // Server thread only.
  struct Client {
    Handle handle;
    bool hello_sent = false;
    std::size_t stats_index = 0;
  };
  std::vector<Client> clients;
  std::string hello;
  bool hello_taken = false;
  std::uint64_t taken_sequence = 0;

  // Written by the server thread, read by stats().
  mutable std::mutex stats_mutex;
  LiveServerStats stats;

  void SendHello(Client& client) {
    std::error_code ec;
    server.send(client.handle, hello, websocketpp::frame::opcode::text, ec);
    client.hello_sent = !ec;
  }

  void OnOpen(Handle handle) {
    // Socket options on the accepted socket (websocketpp's socket-init handler runs before the
    // accept, on a socket that is not open yet).
    std::error_code ec;
    WsServer::connection_ptr con = server.get_con_from_hdl(handle, ec);
    if (!ec && con) {
      asio::ip::tcp::socket& socket = con->get_raw_socket();
      socket.set_option(asio::ip::tcp::no_delay(true), ec);
      if (send_buffer_bytes > 0) {
        socket.set_option(asio::socket_base::send_buffer_size(send_buffer_bytes), ec);
      }
    }
    Client client;
    client.handle = handle;
    {
      std::lock_guard<std::mutex> lock(stats_mutex);
      client.stats_index = stats.clients.size();
      stats.clients.push_back(LiveClientStats{0, 0, true});
    }
    if (hello_taken) SendHello(client);
    clients.push_back(client);
  }

  void OnClose(Handle handle) {
    for (std::size_t i = 0; i < clients.size(); ++i) {
      if (!SameHandle(clients[i].handle, handle)) continue;
      {
        std::lock_guard<std::mutex> lock(stats_mutex);
        stats.clients[clients[i].stats_index].open = false;
      }
      clients.erase(clients.begin() + static_cast<std::ptrdiff_t>(i));
      return;
    }
  }

  void OnHttp(Handle handle) {
    WsServer::connection_ptr con = server.get_con_from_hdl(handle);
    const std::string resource = con->get_resource();
    if (resource == "/" || resource == "/index.html" || resource.rfind("/?", 0) == 0) {
      con->set_status(websocketpp::http::status_code::ok);
      con->append_header("Content-Type", "text/html; charset=utf-8");
      con->append_header("Cache-Control", "no-store");
      con->set_body(page);
    } else {
      con->set_status(websocketpp::http::status_code::not_found);
      con->append_header("Content-Type", "text/plain");
      con->set_body("not found: the viewer is at / and its WebSocket at /ws\n");
    }
  }

  // Sends the hello to clients that lack it, then the newest frame to every client whose
  // previous message has left websocketpp's send queue.
  void Poll() {
    if (!hello_taken && has_hello.load()) {
      std::lock_guard<std::mutex> lock(hello_mutex);
      hello = hello_in;
      hello_taken = true;
    }
    if (hello_taken) {
      for (Client& client : clients) {
        if (!client.hello_sent) SendHello(client);
      }
    }
    std::shared_ptr<const std::string> frame;
    std::uint64_t sequence = 0;
    {
      std::lock_guard<std::mutex> lock(slot_mutex);
      frame = slot;
      sequence = slot_sequence;
    }
    if (frame && sequence != taken_sequence) {
      std::lock_guard<std::mutex> lock(stats_mutex);
      stats.superseded += sequence - taken_sequence - 1;
      taken_sequence = sequence;
      for (Client& client : clients) {
        if (!client.hello_sent) continue;
        std::error_code ec;
        WsServer::connection_ptr con = server.get_con_from_hdl(client.handle, ec);
        if (ec || !con) continue;
        LiveClientStats& s = stats.clients[client.stats_index];
        if (con->get_buffered_amount() > 0) {
          ++s.dropped;
          continue;
        }
        ec = con->send(frame->data(), frame->size(), websocketpp::frame::opcode::binary);
        if (!ec) ++s.sent;
      }
    }
    Schedule();
  }

  void Schedule() {
    timer->expires_after(kPollPeriod);
    timer->async_wait([this](const std::error_code& ec) {
      if (!ec) Poll();
    });
  }

  void Run() {
    for (;;) {
      try {
        server.run();
        break;
      } catch (const std::exception&) {
        // A handler threw (a connection that vanished mid-call): keep serving the others.
      }
    }
    finished.set_value();
  }
};

LiveServer::LiveServer(const std::string& host, int port, std::string page, int send_buffer_bytes)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.page = std::move(page);
  m.send_buffer_bytes = send_buffer_bytes;
  m.server.clear_access_channels(websocketpp::log::alevel::all);
  m.server.clear_error_channels(websocketpp::log::elevel::all);
  std::error_code ec;
  m.server.init_asio(ec);
  if (ec) throw std::runtime_error("cannot start the server: " + ec.message());
  m.server.set_reuse_addr(true);
  m.server.set_http_handler([&m](Handle h) { m.OnHttp(h); });
  m.server.set_validate_handler([&m](Handle h) {
    std::error_code validate_ec;
    WsServer::connection_ptr con = m.server.get_con_from_hdl(h, validate_ec);
    return !validate_ec && con->get_resource() == "/ws";
  });
  m.server.set_open_handler([&m](Handle h) { m.OnOpen(h); });
  m.server.set_close_handler([&m](Handle h) { m.OnClose(h); });
  m.server.set_fail_handler([&m](Handle h) { m.OnClose(h); });
  const asio::ip::address address =
      asio::ip::make_address(host == "localhost" ? std::string("127.0.0.1") : host, ec);
  if (ec) throw std::runtime_error("'" + host + "' is not an IP address");
  m.server.listen(asio::ip::tcp::endpoint(address, static_cast<unsigned short>(port)), ec);
  if (ec) {
    throw std::runtime_error("cannot listen on " + host + ":" + std::to_string(port) + ": " +
                             ec.message());
  }
  m.server.start_accept(ec);
  if (ec) throw std::runtime_error("cannot accept connections: " + ec.message());
  m.port = m.server.get_local_endpoint(ec).port();
  m.timer = std::make_unique<asio::steady_timer>(m.server.get_io_service());
  m.Schedule();
  m.thread = std::thread([&m] { m.Run(); });
}

LiveServer::~LiveServer() {
  Impl& m = *impl_;
  // Let the server thread close everything; a stalled client cannot finish its close handshake,
  // so after a second the io loop is stopped whatever is pending.
  asio::post(m.server.get_io_service(), [&m] {
    m.timer->cancel();
    std::error_code ec;
    m.server.stop_listening(ec);
    const std::vector<Impl::Client> clients = m.clients;
    for (const Impl::Client& client : clients) {
      m.server.close(client.handle, websocketpp::close::status::going_away, "run ended", ec);
    }
  });
  if (m.finished.get_future().wait_for(std::chrono::seconds(1)) != std::future_status::ready) {
    m.server.stop();
  }
  m.thread.join();
}

int LiveServer::port() const { return impl_->port; }

void LiveServer::SetHello(std::string hello) {
  std::lock_guard<std::mutex> lock(impl_->hello_mutex);
  impl_->hello_in = std::move(hello);
  impl_->has_hello = true;
}

void LiveServer::Publish(std::shared_ptr<const std::string> frame) {
  Impl& m = *impl_;
  if (!m.slot_mutex.try_lock()) {
    ++m.busy;
    return;
  }
  m.slot.swap(frame);
  ++m.slot_sequence;
  m.slot_mutex.unlock();
  // `frame` now holds the previous one, released here, outside the lock.
}

LiveServerStats LiveServer::stats() const {
  const Impl& m = *impl_;
  LiveServerStats s;
  {
    std::lock_guard<std::mutex> lock(m.stats_mutex);
    s = m.stats;
  }
  {
    std::lock_guard<std::mutex> lock(m.slot_mutex);
    s.published = m.slot_sequence;
  }
  s.busy = m.busy.load();
  return s;
}

}  // namespace cfswarm
