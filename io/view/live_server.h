// The live view's server: HTTP for the page and a WebSocket that streams the newest frame to
// every browser. websocketpp and asio stay in live_server.cc (compiled as C++17: websocketpp
// 0.8.2 does not compile as C++20), behind this class, like Bullet behind engine/bullet_world.h.
//
// Threads: the server runs its own thread. The simulation thread only calls Publish(), which
// swaps the frame into a one-frame slot with a try-lock and never waits on a socket or on the
// server. The server thread polls the slot every few milliseconds and sends the newest frame to
// each client whose previous frame has left websocketpp's queue; a client that is still sending
// (slow or stalled) skips that frame, which is counted as dropped for it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace cfswarm {

struct LiveClientStats {
  std::uint64_t sent = 0;     // frames handed to the socket
  std::uint64_t dropped = 0;  // frames skipped because the previous one was still queued
  bool open = false;
};

struct LiveServerStats {
  std::uint64_t published = 0;   // Publish() calls that stored their frame
  std::uint64_t superseded = 0;  // frames replaced in the slot before the server thread saw them
  std::uint64_t busy = 0;        // Publish() calls that found the slot locked (frame skipped)
  std::vector<LiveClientStats> clients;  // in the order they connected
};

class LiveServer {
 public:
  // Listens on host:port (port 0: a free port) and serves `page` at "/" and the WebSocket at
  // "/ws". A positive `send_buffer_bytes` sets SO_SNDBUF on every client socket: how much the
  // kernel holds for a slow client before its frames are dropped. Throws std::runtime_error when
  // it cannot listen.
  LiveServer(const std::string& host, int port, std::string page, int send_buffer_bytes);
  ~LiveServer();  // closes the connections (waiting at most about a second) and stops
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  int port() const;  // the port listened on

  // The text message each client gets first, before any frame; clients that connected earlier
  // get it now. Call before the first Publish.
  void SetHello(std::string hello);

  // Offers the newest frame (a binary message). Never blocks.
  void Publish(std::shared_ptr<const std::string> frame);

  LiveServerStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cfswarm
