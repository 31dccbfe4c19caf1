// The command-line programs of io/dds/: the `--dds` options of `cfswarm run`, the external
// planner, the external motor-speed controller, and `cfswarm bench --dds`.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "io/runner.h"

namespace cfswarm::dds {

// `cfswarm run --dds ...`: what the command line sets over the scenario's `dds:` section.
struct DdsOverrides {
  std::optional<int> domain;
  std::optional<double> rate_hz;
  std::optional<std::string> drones;  // auto, all, none, or ids separated by commas
  std::optional<bool> lockstep;
  std::optional<std::vector<std::string>> lockstep_drones;
  std::optional<double> lockstep_timeout_s;
  std::optional<double> command_timeout_s;
  std::optional<bool> land_on_timeout;
};
// The hook that serves a run over DDS (io/dds/bridge.h).
RunOptions::HookFactory MakeDdsHook(DdsOverrides overrides, bool quiet);

// `cfswarm planner`: take off every drone of the swarm served on the domain, fly from the grid to
// a circle, land; prints tracking errors. Returns the exit status.
int RunPlanner(const std::vector<std::string>& args);
// `cfswarm motor-controller`: hover one drone by sending rotor speeds (lockstep partner).
int RunMotorController(const std::vector<std::string>& args);
// `cfswarm bench --dds`: real-time factor and command-to-state latency with a client process.
int RunDdsBench(const std::vector<std::string>& args, const std::string& self_exe);
// The benchmark's client process (`cfswarm dds-bench-client`, started by RunDdsBench).
int RunDdsBenchClient(const std::vector<std::string>& args);

}  // namespace cfswarm::dds
