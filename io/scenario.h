// Scenario files: the world, the vehicles (explicit, or generated from a template and a
// formation), their scripted set-points, disturbances and the run's defaults. The format is
// documented in README.md; every error names the file, the line and the key.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "io/key_table.h"
#include "swarm/formation.h"
#include "swarm/swarm.h"

namespace cfswarm {

// A set-point entry as written, in seconds; `relative` entries are offsets in x and y from the
// vehicle's spawn point (z stays absolute).
struct ActionSpec {
  ScheduledAction::Kind kind = ScheduledAction::Kind::kGoTo;
  double t_s = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // goto target; takeoff/land: z = height
  bool relative = false;                        // `rel`: x, y from the spawn point
  bool from_current = false;                    // `relative: true`: from the current set-point
  bool has_height = false;                      // land: `height` given (else the spawn height)
  double yaw_rad = 0;
  double land_speed_mps = 0.3;
  double duration_s = 0;
  std::shared_ptr<const Trajectory> trajectory;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  // velocity: world velocity
  double yaw_rate_radps = 0;
  double roll_rad = 0, pitch_rad = 0, thrust_N = 0;  // attitude
};

struct DisturbanceSpec {
  double t_s = 0;
  double duration_s = 0;
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d tau_B = Eigen::Vector3d::Zero();
};

struct MotorSpeedsSpec {
  double t_s = 0;
  RotorSpeeds omega{};
};

// A vehicle as the file describes it, before times become ticks.
struct VehicleTemplate {
  VehicleSpec spec;  // id, params, controller, estimator, spawn (unused for templates)
  std::vector<ActionSpec> actions;
  std::vector<DisturbanceSpec> disturbances;
  std::vector<MotorSpeedsSpec> motor_speeds;
};

struct VehicleGroup {
  std::string id_prefix = "cf";
  int first_index = 1;  // ids are id_prefix + (first_index + i)
  VehicleTemplate vehicle;
  FormationSpec formation;
  double stagger_s = 0;  // vehicle i's schedule is delayed by i * stagger_s
};

struct LogOptions {
  double rate_hz = 100;               // rows per vehicle per simulated second
  std::vector<std::string> vehicles;  // empty: all
};

// A drone as crazyswarm2's crazyflies.yaml describes it (io/crazyflies.h): what the DDS bridge
// answers for robots.<id>.* and the firmware parameters it sets at start.
struct CrazyswarmRobotSpec {
  std::string id;
  std::string uri;
  std::string type;
  std::vector<double> initial_position;  // m, as the file gives it
  bool enabled = true;
  std::vector<std::pair<std::string, double>> firmware_params;  // "group.name", value
};

// The `dds:` section: how `cfswarm run --dds` serves the swarm (README "DDS interface").
// Command-line options override it.
struct DdsSpec {
  int domain = -1;       // -1: $ROS_DOMAIN_ID, else 0
  double rate_hz = 100;  // rt/swarm/state and rt/clock; in lockstep, the control period
  // Drones with per-drone (ROS-facing) topics: "auto" (all, up to 50 drones), "all", "none", or
  // the ids in `drone_ids`.
  std::string drones = "auto";
  std::vector<std::string> drone_ids;
  double pose_rate_hz = 100, odom_rate_hz = 100, imu_rate_hz = 100, status_rate_hz = 10;
  double scan_rate_hz = 10;        // /cfN/scan of drones with a Multi-ranger deck
  double command_timeout_s = 0;    // simulated seconds without a command; 0: hold forever
  bool land_on_timeout = false;    // after command_timeout_s: land (else hold)
  double max_command_age_s = 0.5;  // older stamps are stale (free-running mode)
  double max_speed_mps = 5;        // velocity set-points above this are out of bounds
  bool lockstep = false;
  std::vector<std::string> lockstep_drones;  // empty: every drone without scripted set-points
  double lockstep_timeout_s = 10;            // wall seconds to wait for a period's commands
  // The robots of a crazyflies.yaml (io/crazyflies.h), by vehicle; empty: crazyswarm2's
  // defaults for every vehicle (io/dds/crazyswarm.h, DefaultRobots).
  std::vector<CrazyswarmRobotSpec> crazyswarm_robots;
};

struct Scenario {
  std::string file;
  double duration_s = 10;
  SwarmConfig swarm;  // vehicles fully expanded, times in ticks
  std::vector<VehicleGroup> groups;
  LogOptions log;
  DdsSpec dds;
  // The `crazyflies:` key: crazyswarm2's crazyflies.yaml (its path resolved against the
  // scenario's folder), whose robots replace the vehicles when the run starts (io/crazyflies.h,
  // `cfswarm run --crazyflies`); "" if none.
  std::string crazyflies;
};

Scenario LoadScenario(const std::string& path);

// The scenario file's key tables as the README shows them (io/key_table.h), from the same rows
// LoadScenario reads with.
struct KeyTableDoc {
  const char* name;     // "scenario", "vehicle", "swarm", "dds"
  const char* caption;  // what the table lists
  std::vector<KeyDoc> keys;
};
std::vector<KeyTableDoc> ScenarioKeyTables();

// The world of a world file (the keys of `world:` at its top level, as in worlds/*.yaml), or of a
// scenario file (a map with `vehicles` or `swarms`: its `world:`), with LoadScenario's checks and
// errors. For tools that draw a world (cfswarm view); a gust's ticks assume the file's physics
// rate (1000 Hz for a world file).
WorldSpec LoadWorld(const std::string& path);

// The specs of a group's vehicles at the physics rate (the benchmark re-expands with other counts).
std::vector<VehicleSpec> ExpandGroup(const VehicleGroup& group, int physics_rate_hz);
// The same, appended to `out` (one vector for a scenario's swarms, no copies).
void ExpandGroup(const VehicleGroup& group, int physics_rate_hz, std::vector<VehicleSpec>* out);
VehicleSpec Instantiate(const VehicleTemplate& vehicle, const std::string& id,
                        const Eigen::Vector3d& spawn_p_W, double spawn_yaw_rad, double delay_s,
                        int physics_rate_hz);

}  // namespace cfswarm
