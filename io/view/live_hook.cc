#include "io/view/live_hook.h"

#include <chrono>
#include <cstdio>
#include <thread>

#include "io/input_error.h"
#include "io/run_hook.h"
#include "io/scenario.h"
#include "io/view/frame.h"
#include "io/view/page_data.h"

namespace cfswarm {
namespace {

using SteadyClock = std::chrono::steady_clock;

class LiveView final : public RunHook {
 public:
  LiveView(const LiveViewOptions& options, const Scenario& scenario)
      : options_(options),
        scenario_file_(scenario.file),
        period_(std::chrono::duration_cast<SteadyClock::duration>(
            std::chrono::duration<double>(1.0 / options.frame_rate_hz))) {
    // The swarm holds no obstacle shapes once Bullet has them: read the world again.
    world_json_ = WorldJson(LoadWorld(scenario.file));
    try {
      server_ = std::make_unique<LiveServer>(options.host, options.port,
                                             std::string(PageWithData("{\"mode\":\"live\"}")),
                                             options.send_buffer_bytes);
    } catch (const std::runtime_error& e) {
      throw InputError(std::string("--view: ") + e.what());
    }
  }

  void Begin(Swarm& swarm, double duration_s) override {
    server_->SetHello(LiveHelloJson(swarm, scenario_file_, duration_s, world_json_));
    if (!options_.quiet) {
      std::fprintf(stderr, "view: http://%s:%d/ (live, %.0f frames/s)\n", options_.host.c_str(),
                   server_->port(), options_.frame_rate_hz);
    }
    if (options_.on_listening) options_.on_listening(server_->port());
    const auto now = SteadyClock::now();
    rtf_wall_ = now;
    rtf_sim_s_ = swarm.clock().seconds();
    MakeFrame(swarm, now);
  }

  void BetweenTicks(Swarm& swarm) override {
    // One clock read per tick boundary; a frame only when one is due.
    const auto now = SteadyClock::now();
    if (now >= next_frame_) MakeFrame(swarm, now);
  }

  void End(const Swarm& swarm) override {
    MakeFrame(swarm, SteadyClock::now());
    // Give the server thread a moment to send the last frame before it closes.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const LiveServerStats stats = server_->stats();
    if (options_.stats_out) *options_.stats_out = stats;
    if (!options_.quiet) {
      std::fprintf(stderr, "view: %llu frames made, %llu replaced before sending",
                   static_cast<unsigned long long>(stats.published),
                   static_cast<unsigned long long>(stats.superseded));
      for (std::size_t i = 0; i < stats.clients.size(); ++i) {
        std::fprintf(stderr, "; client %zu: %llu sent, %llu dropped", i + 1,
                     static_cast<unsigned long long>(stats.clients[i].sent),
                     static_cast<unsigned long long>(stats.clients[i].dropped));
      }
      std::fprintf(stderr, "\n");
    }
    server_.reset();
  }

 private:
  void MakeFrame(const Swarm& swarm, SteadyClock::time_point now) {
    // The real-time factor over windows of at least half a second.
    const double wall_s = std::chrono::duration<double>(now - rtf_wall_).count();
    if (wall_s >= 0.5) {
      rtf_ = (swarm.clock().seconds() - rtf_sim_s_) / wall_s;
      rtf_wall_ = now;
      rtf_sim_s_ = swarm.clock().seconds();
    }
    auto frame = std::make_shared<std::string>();
    EncodeFrame(swarm, sequence_++, rtf_, frame.get());
    server_->Publish(std::move(frame));
    next_frame_ = std::max(next_frame_ + period_, now);
    if (next_frame_ > now + period_) next_frame_ = now + period_;
  }

  LiveViewOptions options_;
  std::string scenario_file_;
  std::string world_json_;
  std::unique_ptr<LiveServer> server_;
  SteadyClock::duration period_;
  SteadyClock::time_point next_frame_{};
  SteadyClock::time_point rtf_wall_{};
  double rtf_sim_s_ = 0;
  double rtf_ = 0;
  std::uint32_t sequence_ = 0;
};

}  // namespace

std::string LiveHelloJson(const Swarm& swarm, const std::string& scenario, double duration_s,
                          const std::string& world_json) {
  std::string ids, spawn;
  for (int i = 0; i < swarm.size(); ++i) {
    if (i > 0) {
      ids += ',';
      spawn += ',';
    }
    ids += JsonString(swarm.vehicle(i).id());
    const Eigen::Vector3d& p = swarm.state(i).p_W;
    spawn += JsonNumber(p.x()) + "," + JsonNumber(p.y()) + "," + JsonNumber(p.z());
  }
  return "{\"type\":\"hello\",\"version\":1,\"scenario\":" + JsonString(scenario) + ",\"ids\":[" +
         ids + "],\"physics_rate_hz\":" + std::to_string(swarm.clock().rate_hz) +
         ",\"duration_s\":" + JsonNumber(duration_s) + ",\"spawn\":[" + spawn +
         "],\"world\":" + world_json + "}";
}

RunOptions::HookFactory LiveViewHook(LiveViewOptions options) {
  if (!(options.frame_rate_hz > 0)) throw InputError("--view: the frame rate must be positive");
  return [options](Swarm&, const Scenario& scenario) -> std::unique_ptr<RunHook> {
    return std::make_unique<LiveView>(options, scenario);
  };
}

}  // namespace cfswarm
