// The cfswarm command line: run a scenario, or benchmark the engine.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/bench.h"
#include "io/dds/programs.h"
#include "io/map_tool.h"
#include "io/runner.h"
#include "io/text.h"
#include "io/view/live_hook.h"
#include "io/view/replay_page.h"

namespace {

constexpr const char* kHelp =
    R"(cfswarm - a software-in-the-loop simulator for swarms of Crazyflie 2.0

Usage:
  cfswarm run SCENARIO.yaml [options]   run a scenario headless (--dds: serve it over DDS)
  cfswarm planner [options]             an external planner over DDS (cfswarm planner --help)
  cfswarm motor-controller [options]    an external rotor-speed controller over DDS, lockstep
  cfswarm bench [options]               measure speed for a range of swarm sizes and threads
  cfswarm bench --dds [options]         measure the cost and latency of DDS
  cfswarm map build DESC.yaml -o OUT.bt  build an OctoMap obstacle map from a description
  cfswarm map stats FILE.bt|FILE.ot     print a map's statistics (cfswarm map --help)
  cfswarm view LOG.csv [options]        write a self-contained HTML page that replays a log in 3D
  cfswarm --help | --version

run options:
  --duration S          simulated seconds (default: the scenario's 'duration')
  --seed N              random seed of the sensor noise (default: the scenario's 'seed')
  --threads N           worker threads including the main one (default: 1 below 400 vehicles,
                        else the number of cores); results are bit-identical for any N
  --log FILE.csv        write the state log (README "Log columns")
  --log-rate HZ         rows per vehicle per simulated second (default: the scenario's log.rate,
                        else 100); must divide the physics rate
  --log-vehicles A,B    log only these vehicle ids (default: the scenario's log.vehicles, else all)
  --contacts FILE.csv   write every contact event (time, bodies, impulse, crash)
  --plot FILE.png       plot the run (one vehicle: states against time; a swarm: top view of the
                        tracks and z against time); needs python3-matplotlib
  --realtime            pace the simulation to the wall clock (default: as fast as possible,
                        but paced with --view)
  --quiet               print only errors
  --view                serve the live 3D view at http://127.0.0.1:8765/ while the run goes
                        (paces the run to the wall clock unless --no-realtime)
  --port P              the live view's port (default 8765; 0: any free port)
  --view-host ADDR      the address it listens on (default 127.0.0.1: this machine only)
  --no-realtime         with --view: run as fast as possible

run options for DDS (README "DDS interface"; the scenario's dds: section sets their defaults):
  --dds                 serve the run over Cyclone DDS: rt/swarm/state, rt/clock, rt/swarm/cmd and
                        ROS 2 topics per drone (rt/<id>/pose, odom, imu, status, cmd_position,
                        cmd_full_state, cmd_velocity_world, cmd_vel, cmd_motor_speeds, takeoff,
                        land, go_to, stop, and crazyswarm2's takeoff, land, go_to and
                        notify_setpoints_stop services); drones without scripted set-points wait
                        for commands
  --domain N            DDS domain id (default: the scenario's dds.domain, else $ROS_DOMAIN_ID,
                        else 0)
  --dds-rate HZ         rt/swarm/state and rt/clock rate, and the lockstep period (default 100)
  --dds-drones SET      drones with per-drone topics: auto (all up to 50), all, none, or A,B,...
  --lockstep            advance one period only when every externally controlled drone has sent
                        its command stamped with the period's time (co-simulation)
  --lockstep-drones A,B the drones lockstep waits for (default: those without scripted set-points)
  --lockstep-timeout S  wall seconds to wait for a period's commands before going on without the
                        late drones (default 10)
  --command-timeout S   simulated seconds without a command after which a drone lands or holds
  --on-timeout hold|land  (default hold)

view options:
  --world FILE          draw the world of a world file (worlds/*.yaml) or of a scenario file
  --contacts FILE.csv   show the contact events of 'run --contacts'
  -o FILE.html          the page to write (default view.html)
  --rate HZ             frames per second kept in the page, at most (default 30)
  --quiet               print only errors

bench options:
  --vehicles LIST       swarm sizes (default 1,10,100,1000,10000)
  --threads LIST        thread counts (default 1,2)
  --seconds S           simulated seconds per case (default 2)
  --scenario FILE       the scenario whose first swarm is replicated (default scenarios/swarm_1000.yaml)
  --voxels LIST         occupied 5 cm voxels of static clutter under the swarm (default 0), e.g.
                        0,10000,100000: the cost of obstacle maps
  --json FILE           also write the results as JSON
  --dds                 instead: one swarm (--vehicles N, default 1000; --threads N, default 2;
                        --seconds S, default 5; --rate HZ, default 100) without and with DDS, and
                        the command-to-state latency seen by a client process on loopback

Exit status: 0 success, 1 the simulation failed (a vehicle's state went non-finite), 2 bad input.
Scenario format, log columns, model and architecture: README.md.
)";

[[noreturn]] void Usage(const std::string& message) {
  std::fprintf(stderr, "cfswarm: %s\nTry 'cfswarm --help'.\n", message.c_str());
  std::exit(2);
}

double ParseDouble(const std::string& flag, const std::string& text, double lo) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(v >= lo) || v > 1e12) {
    Usage(flag + " expects a number >= " + std::to_string(lo) + ", got '" + text + "'");
  }
  return v;
}

long ParseInt(const std::string& flag, const std::string& text, long lo) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v < lo) {
    Usage(flag + " expects a whole number >= " + std::to_string(lo) + ", got '" + text + "'");
  }
  return v;
}

// Walks "--flag value" pairs.
class Args {
 public:
  Args(int argc, char** argv, int first) : args_(argv + first, argv + argc) {}
  bool Next(std::string* flag) {
    if (i_ >= args_.size()) return false;
    *flag = args_[i_++];
    return true;
  }
  std::string Value(const std::string& flag) {
    if (i_ >= args_.size()) Usage(flag + " needs a value");
    return args_[i_++];
  }

 private:
  std::vector<std::string> args_;
  std::size_t i_ = 0;
};

int Run(int argc, char** argv) {
  cfswarm::RunOptions options;
  cfswarm::dds::DdsOverrides dds;
  bool serve_dds = false;
  Args args(argc, argv, 2);
  std::string flag;
  bool view = false;
  std::optional<bool> realtime;
  cfswarm::LiveViewOptions view_options;
  while (args.Next(&flag)) {
    if (flag == "--help" || flag == "-h") {
      std::fputs(kHelp, stdout);
      return 0;
    } else if (flag == "--duration") {
      options.duration_s = ParseDouble(flag, args.Value(flag), 0.0);
    } else if (flag == "--seed") {
      options.seed = static_cast<std::uint64_t>(ParseInt(flag, args.Value(flag), 0));
    } else if (flag == "--threads") {
      options.threads = static_cast<int>(ParseInt(flag, args.Value(flag), 1));
    } else if (flag == "--log") {
      options.log_path = args.Value(flag);
    } else if (flag == "--log-rate") {
      options.log_rate_hz = ParseDouble(flag, args.Value(flag), 1e-9);
    } else if (flag == "--log-vehicles") {
      options.log_vehicles = cfswarm::SplitList(args.Value(flag));
    } else if (flag == "--contacts") {
      options.contacts_path = args.Value(flag);
    } else if (flag == "--plot") {
      options.plot_path = args.Value(flag);
    } else if (flag == "--realtime") {
      realtime = true;
    } else if (flag == "--no-realtime") {
      realtime = false;
    } else if (flag == "--view") {
      view = true;
    } else if (flag == "--port") {
      view_options.port = static_cast<int>(ParseInt(flag, args.Value(flag), 0));
      if (view_options.port > 65535) Usage("--port expects a port number up to 65535");
    } else if (flag == "--view-host") {
      view_options.host = args.Value(flag);
    } else if (flag == "--quiet") {
      options.quiet = true;
    } else if (flag == "--dds") {
      serve_dds = true;
    } else if (flag == "--domain") {
      dds.domain = static_cast<int>(ParseInt(flag, args.Value(flag), 0));
      if (*dds.domain > 232) Usage("--domain expects a domain id in [0, 232]");
    } else if (flag == "--dds-rate") {
      dds.rate_hz = ParseDouble(flag, args.Value(flag), 1e-3);
    } else if (flag == "--dds-drones") {
      dds.drones = args.Value(flag);
    } else if (flag == "--lockstep") {
      dds.lockstep = true;
    } else if (flag == "--lockstep-drones") {
      dds.lockstep_drones = cfswarm::SplitList(args.Value(flag));
    } else if (flag == "--lockstep-timeout") {
      dds.lockstep_timeout_s = ParseDouble(flag, args.Value(flag), 1e-3);
    } else if (flag == "--command-timeout") {
      dds.command_timeout_s = ParseDouble(flag, args.Value(flag), 0.0);
    } else if (flag == "--on-timeout") {
      const std::string v = args.Value(flag);
      if (v != "hold" && v != "land") Usage("--on-timeout expects hold or land, got '" + v + "'");
      dds.land_on_timeout = v == "land";
    } else if (!flag.empty() && flag[0] == '-') {
      Usage("unknown option '" + flag + "' for 'run'");
    } else if (options.scenario.empty()) {
      options.scenario = flag;
    } else {
      Usage("'run' takes one scenario file, got a second: '" + flag + "'");
    }
  }
  if (options.scenario.empty()) Usage("'run' needs a scenario file");
  const bool dds_options = dds.domain || dds.rate_hz || dds.drones || dds.lockstep ||
                           dds.lockstep_drones || dds.lockstep_timeout_s || dds.command_timeout_s ||
                           dds.land_on_timeout;
  if (dds_options && !serve_dds) Usage("DDS options need --dds");
  if (serve_dds) options.hooks.push_back(cfswarm::dds::MakeDdsHook(dds, options.quiet));
  // A live view is watched at the wall clock's pace unless asked otherwise.
  options.realtime = realtime.value_or(view);
  if (view) {
    view_options.quiet = options.quiet;
    options.hooks.push_back(cfswarm::LiveViewHook(view_options));
  }
  return cfswarm::RunScenario(options);
}

int View(int argc, char** argv) {
  cfswarm::ViewOptions options;
  Args args(argc, argv, 2);
  std::string flag;
  while (args.Next(&flag)) {
    if (flag == "--help" || flag == "-h") {
      std::fputs(kHelp, stdout);
      return 0;
    } else if (flag == "--world") {
      options.world_path = args.Value(flag);
    } else if (flag == "--contacts") {
      options.contacts_path = args.Value(flag);
    } else if (flag == "-o" || flag == "--output") {
      options.out_path = args.Value(flag);
    } else if (flag == "--rate") {
      options.rate_hz = ParseDouble(flag, args.Value(flag), 1e-3);
    } else if (flag == "--quiet") {
      options.quiet = true;
    } else if (!flag.empty() && flag[0] == '-') {
      Usage("unknown option '" + flag + "' for 'view'");
    } else if (options.log_path.empty()) {
      options.log_path = flag;
    } else {
      Usage("'view' takes one log file, got a second: '" + flag + "'");
    }
  }
  if (options.log_path.empty()) Usage("'view' needs a log file (cfswarm run --log)");
  return cfswarm::RunView(options);
}

int Bench(int argc, char** argv) {
  for (int i = 2; i < argc; ++i) {
    if (std::strcmp(argv[i], "--dds") == 0) {
      std::vector<std::string> rest;
      for (int k = 2; k < argc; ++k) {
        if (k != i) rest.push_back(argv[k]);
      }
      std::error_code ec;
      const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
      return cfswarm::dds::RunDdsBench(rest, ec ? std::string(argv[0]) : self.string());
    }
  }
  cfswarm::BenchOptions options;
  Args args(argc, argv, 2);
  std::string flag;
  auto int_list = [&](const std::string& f, const std::string& text) {
    std::vector<int> out;
    for (const auto& part : cfswarm::SplitList(text))
      out.push_back(static_cast<int>(ParseInt(f, part, 1)));
    if (out.empty()) Usage(f + " needs a comma-separated list");
    return out;
  };
  while (args.Next(&flag)) {
    if (flag == "--help" || flag == "-h") {
      std::fputs(kHelp, stdout);
      return 0;
    } else if (flag == "--vehicles") {
      options.vehicles = int_list(flag, args.Value(flag));
    } else if (flag == "--threads") {
      options.threads = int_list(flag, args.Value(flag));
    } else if (flag == "--seconds") {
      options.seconds = ParseDouble(flag, args.Value(flag), 1e-3);
    } else if (flag == "--scenario") {
      options.scenario = args.Value(flag);
    } else if (flag == "--voxels") {
      options.voxels.clear();
      for (const auto& part : cfswarm::SplitList(args.Value(flag))) {
        options.voxels.push_back(static_cast<int>(ParseInt(flag, part, 0)));
      }
      if (options.voxels.empty()) Usage(flag + " needs a comma-separated list");
    } else if (flag == "--json") {
      options.json_path = args.Value(flag);
    } else {
      Usage("unknown option '" + flag + "' for 'bench'");
    }
  }
  return cfswarm::RunBench(options);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) Usage("missing command");
  const std::string command = argv[1];
  if (command == "--help" || command == "-h" || command == "help") {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (command == "--version") {
    std::puts("cfswarm 0.1");
    return 0;
  }
  if (command == "run") return Run(argc, argv);
  if (command == "bench") return Bench(argc, argv);
  if (command == "view") return View(argc, argv);
  if (command == "map") return cfswarm::RunMapTool(std::vector<std::string>(argv + 2, argv + argc));
  const std::vector<std::string> rest(argv + 2, argv + argc);
  if (command == "planner") return cfswarm::dds::RunPlanner(rest);
  if (command == "motor-controller") return cfswarm::dds::RunMotorController(rest);
  if (command == "dds-bench-client") return cfswarm::dds::RunDdsBenchClient(rest);
  Usage("unknown command '" + command + "'");
}
