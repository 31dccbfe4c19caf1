// The DDS bridge of `cfswarm run --dds`: per-drone ROS 2 topics, the swarm-wide state and command
// topics and rt/clock, over Cyclone DDS. It is a RunHook: commands that arrived are checked and
// applied at the tick boundary, never from a DDS thread into the middle of a tick, and the state
// is published there. In lockstep mode it also waits there for every externally controlled drone's
// command for the period (README "DDS interface").
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/dds/command.h"
#include "io/run_hook.h"
#include "io/scenario.h"

namespace cfswarm::dds {

// One topic the simulator serves: its DDS name, its type name on the wire, and its direction.
struct TopicInfo {
  std::string name;       // e.g. rt/cf1/pose
  std::string type_name;  // e.g. geometry_msgs::msg::dds_::PoseStamped_
  bool command = false;   // read by the simulator (else written)
};
// The per-drone topics of drone `id`, then (with id "") the simulator's own.
std::vector<TopicInfo> DroneTopics(const std::string& id);
std::vector<TopicInfo> SimulatorTopics();

// What happened to one drone's commands.
struct CommandCounters {
  std::uint32_t accepted = 0;
  std::array<std::uint32_t, kNumRejections> rejected{};  // by Rejection
  std::uint32_t rejected_total() const;
  std::string last_rejection;
};

class DdsBridge final : public RunHook {
 public:
  // Throws InputError for bad options (unknown ids, rates that do not divide the physics rate)
  // and DdsError if DDS cannot start.
  DdsBridge(Swarm& swarm, const DdsSpec& spec, bool quiet);
  ~DdsBridge() override;

  void Begin(Swarm& swarm, double duration_s) override;
  void BetweenTicks(Swarm& swarm) override;
  void End(const Swarm& swarm) override;

  const CommandCounters& counters(int vehicle) const;
  std::uint32_t unknown_id_commands() const;

  struct Impl;  // opaque: DDS stays in bridge.cc

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace cfswarm::dds
