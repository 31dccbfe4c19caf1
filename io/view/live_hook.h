// `cfswarm run --view`: a RunHook that serves the viewer page on localhost and streams the
// swarm's poses (io/view/frame.h) to it at about 30 frames per wall-clock second. The hook never
// slows the run: at a tick boundary it reads the clock and, when a frame is due, copies the poses
// into a new buffer and hands it to LiveServer::Publish, which never waits.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "io/runner.h"
#include "io/view/live_server.h"

namespace cfswarm {

struct LiveViewOptions {
  std::string host = "127.0.0.1";  // loopback only, unless asked otherwise
  int port = 8765;                 // 0: any free port
  double frame_rate_hz = 30;       // frames per wall-clock second
  // SO_SNDBUF of each browser's socket: a slow browser holds at most this much of old frames in
  // the kernel before frames are dropped for it (the kernel doubles it).
  int send_buffer_bytes = 64 * 1024;
  bool quiet = false;
  // Called once the server listens, with its port (tests use port 0).
  std::function<void(int port)> on_listening;
  // Filled when the run ends (tests).
  std::shared_ptr<LiveServerStats> stats_out;
};

// The hook factory for RunOptions::hooks. It throws InputError when the port cannot be opened.
RunOptions::HookFactory LiveViewHook(LiveViewOptions options);

// The hello message: {"type": "hello", "version": 1, "scenario", "ids", "physics_rate_hz",
// "duration_s", "spawn": [x, y, z, ...] of tick 0, "world": WorldJson}.
std::string LiveHelloJson(const Swarm& swarm, const std::string& scenario, double duration_s,
                          const std::string& world_json);

}  // namespace cfswarm
