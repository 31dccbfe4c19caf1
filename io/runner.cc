#include "io/runner.h"

#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "io/crazyflies.h"
#include "io/csv_log.h"
#include "io/input_error.h"
#include "io/param_files.h"
#include "io/run_hook.h"
#include "io/scenario.h"
#include "io/text.h"

namespace cfswarm {
namespace {

using SteadyClock = std::chrono::steady_clock;

// Ctrl-C (or SIGTERM) ends a run cleanly at the next tick boundary: the log is complete.
volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void OnInterrupt(int) { g_interrupted = 1; }

void PrintSummary(const Swarm& swarm, double wall_s) {
  const double sim_s = swarm.clock().seconds();
  const double steps = static_cast<double>(swarm.clock().tick) * swarm.size();
  std::fprintf(stderr,
               "done: %.2f s simulated in %.3f s wall, real-time factor %.1fx, %.3g "
               "vehicle-steps/s, %d thread(s)\n",
               sim_s, wall_s, sim_s / wall_s, steps / wall_s, swarm.threads());
  std::fprintf(stderr, "contacts: %lld (crashes: %lld)\n",
               static_cast<long long>(swarm.contact_count()),
               static_cast<long long>(swarm.crash_count()));
  // Distance of each vehicle to its active position set-point.
  double worst = -1, sum = 0;
  int flying = 0, worst_i = -1;
  for (int i = 0; i < swarm.size(); ++i) {
    const Setpoint& sp = swarm.vehicle(i).setpoint();
    if (sp.kind != SetpointKind::kPosition) continue;
    const double d = (swarm.state(i).p_W - sp.p_W).norm();
    sum += d;
    ++flying;
    if (d > worst) {
      worst = d;
      worst_i = i;
    }
  }
  if (flying > 0) {
    std::fprintf(stderr,
                 "distance to set-point: mean %.2f cm, max %.2f cm (%s), %d vehicle(s) with a "
                 "position set-point\n",
                 100 * sum / flying, 100 * worst, swarm.vehicle(worst_i).id().c_str(), flying);
  }
  if (swarm.size() <= 8) {
    for (int i = 0; i < swarm.size(); ++i) {
      const BodyState& s = swarm.state(i);
      std::fprintf(stderr, "  %-8s x %+.4f y %+.4f z %+.4f m  status %s\n",
                   swarm.vehicle(i).id().c_str(), s.p_W.x(), s.p_W.y(), s.p_W.z(),
                   ToString(swarm.vehicle(i).status()));
    }
  }
}

}  // namespace

int DefaultThreads(int vehicles) {
  // Below a few hundred vehicles a tick is too short to share: one thread is faster (cfswarm
  // bench: 100 drones 0.58 us per vehicle-step on 1 thread, 0.64 on 2).
  if (vehicles < kMinVehiclesPerExtraThread) return 1;
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

std::string PythonForPlots() {
  if (const char* p = std::getenv("CFSWARM_PYTHON"); p && *p) return p;
  if (std::filesystem::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

int RunScenario(const RunOptions& options) {
  // Until the first tick, anything that goes wrong comes from the input (the scenario, its
  // files, the options): exit status 2. After it, the run failed: 1.
  bool running = false;
  try {
    const auto setup_start = SteadyClock::now();
    const double rss_start_kib = ProcessMemoryKiB("VmRSS:");
    Scenario scenario = LoadScenario(options.scenario);
    const std::string& crazyflies =
        options.crazyflies.empty() ? scenario.crazyflies : options.crazyflies;
    if (!crazyflies.empty()) ApplyCrazyflies(ReadCrazyflies(crazyflies), &scenario);
    if (options.seed) scenario.swarm.seed = *options.seed;
    const double duration_s = options.duration_s.value_or(scenario.duration_s);
    const double log_rate_hz = options.log_rate_hz.value_or(scenario.log.rate_hz);
    const int threads =
        options.threads.value_or(DefaultThreads(static_cast<int>(scenario.swarm.vehicles.size())));
    Swarm swarm(std::move(scenario.swarm), threads);
    const Clock& clock = swarm.clock();
    const Tick end_tick = clock.TickAt(duration_s);

    // The scenario's own log.rate was checked where it was read; an option is checked here.
    const Tick log_divisor = Schedule::TicksPerPeriod(log_rate_hz, clock.rate_hz);
    if (log_divisor == 0)
      throw InputError("--log-rate " + Schedule::NotADivisor(log_rate_hz, clock.rate_hz));

    std::vector<int> logged;
    const auto& names = options.log_vehicles.empty() ? scenario.log.vehicles : options.log_vehicles;
    if (names.empty()) {
      for (int i = 0; i < swarm.size(); ++i) logged.push_back(i);
    } else {
      for (const std::string& id : names) {
        const int i = swarm.IndexOf(id);
        if (i < 0) throw InputError("--log-vehicles: unknown vehicle id '" + id + "'");
        logged.push_back(i);
      }
      // Rows in the swarm's (natural id) order, each vehicle once, whatever order they were named
      // in.
      std::sort(logged.begin(), logged.end());
      logged.erase(std::unique(logged.begin(), logged.end()), logged.end());
    }
    std::string log_path = options.log_path;
    bool temporary_log = false;
    if (log_path.empty() && !options.plot_path.empty()) {
      log_path = (std::filesystem::temp_directory_path() /
                  ("cfswarm_" + std::to_string(::getpid()) + ".csv"))
                     .string();
      temporary_log = true;
    }
    std::unique_ptr<CsvLog> log;
    if (!log_path.empty()) log = std::make_unique<CsvLog>(log_path, swarm, logged);
    std::unique_ptr<ContactLog> contacts;
    if (!options.contacts_path.empty())
      contacts = std::make_unique<ContactLog>(options.contacts_path);

    std::vector<std::unique_ptr<RunHook>> hooks;
    for (const auto& make : options.hooks) hooks.push_back(make(swarm, scenario));
    if (!options.quiet) {
      // Setup: loading, building the swarm and its hooks. Memory: the growth of the peak resident
      // set over it, per vehicle (as `cfswarm bench` reports it).
      const double setup_s =
          std::chrono::duration<double>(SteadyClock::now() - setup_start).count();
      const double kib_per_vehicle =
          (ProcessMemoryKiB("VmHWM:") - rss_start_kib) / std::max(1, swarm.size());
      std::fprintf(stderr,
                   "cfswarm: %s: %d vehicle(s), %.1f s at %d Hz, %d thread(s)%s; setup %.2f s, "
                   "%.1f KiB per vehicle\n",
                   options.scenario.c_str(), swarm.size(), duration_s, clock.rate_hz, threads,
                   options.realtime ? ", real time" : "", setup_s, kib_per_vehicle);
    }
    g_interrupted = 0;
    std::signal(SIGINT, OnInterrupt);
    std::signal(SIGTERM, OnInterrupt);
    running = true;
    for (auto& hook : hooks) hook->Begin(swarm, duration_s);
    const auto start = SteadyClock::now();
    auto last_report = start;
    Tick report_tick = 0;
    int status = 0;
    for (;;) {
      for (auto& hook : hooks) hook->BetweenTicks(swarm);
      if (log && clock.tick % log_divisor == 0) log->Write(swarm);
      if (clock.tick >= end_tick) break;
      if (g_interrupted) {
        std::fprintf(stderr, "cfswarm: interrupted at t = %.3f s\n", clock.seconds());
        break;
      }
      if (options.stop && options.stop()) break;
      swarm.Step();
      if (contacts) contacts->Write(swarm);
      if (!swarm.healthy()) {
        std::fprintf(stderr, "cfswarm: simulation stopped: %s\n", swarm.health_message().c_str());
        if (log) log->Write(swarm);
        status = 1;
        break;
      }
      if (options.realtime) {
        const auto due = start + std::chrono::duration<double>(clock.seconds());
        std::this_thread::sleep_until(due);
      }
      if ((clock.tick & 255) == 0 && !options.quiet) {
        const auto now = SteadyClock::now();
        const double since = std::chrono::duration<double>(now - last_report).count();
        if (since >= 1.0) {
          const double rtf = static_cast<double>(clock.tick - report_tick) / clock.rate_hz / since;
          std::fprintf(stderr, "  t = %7.2f / %.2f s  (%3.0f%%)  real-time factor %.1fx\n",
                       clock.seconds(), duration_s, 100.0 * clock.seconds() / duration_s, rtf);
          last_report = now;
          report_tick = clock.tick;
        }
      }
    }
    const double wall_s = std::chrono::duration<double>(SteadyClock::now() - start).count();
    for (auto& hook : hooks) hook->End(swarm);
    hooks.clear();
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    log.reset();
    contacts.reset();
    if (!options.quiet) PrintSummary(swarm, wall_s);
    if (!log_path.empty() && !temporary_log && !options.quiet)
      std::fprintf(stderr, "log: %s\n", log_path.c_str());

    if (!options.plot_path.empty()) {
      const std::string script =
          (std::filesystem::path(DataDir()) / "tools" / "plot_log.py").string();
      const std::string command = ShellQuote(PythonForPlots()) + " " + ShellQuote(script) + " " +
                                  ShellQuote(log_path) + " -o " + ShellQuote(options.plot_path);
      const int rc = std::system(command.c_str());
      if (temporary_log) std::filesystem::remove(log_path);
      if (rc != 0) {
        std::fprintf(stderr, "cfswarm: the plot failed (%s)\n", command.c_str());
        return status != 0 ? status : 1;
      }
      if (!options.quiet) std::fprintf(stderr, "plot: %s\n", options.plot_path.c_str());
    }
    return status;
  } catch (const InputError& e) {
    std::fprintf(stderr, "cfswarm: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "cfswarm: %s: %s\n", options.scenario.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    if (!running) {
      std::fprintf(stderr, "cfswarm: %s: %s\n", options.scenario.c_str(), e.what());
      return 2;
    }
    std::fprintf(stderr, "cfswarm: the run failed: %s\n", e.what());
    return 1;
  }
}

}  // namespace cfswarm
