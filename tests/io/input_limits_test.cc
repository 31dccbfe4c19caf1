// Issue 16, items 3, 5, 6 and 7: input that used to be accepted silently (and then flown wrong)
// is refused at load with the file, the line and the key; limits are checked before any cast.
#include <doctest/doctest.h>

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/clock.h"
#include "engine/limits.h"
#include "io/input_error.h"
#include "io/scenario.h"
#include "io/yaml_params.h"
#include "swarm/partitioner.h"
#include "tests/support/files.h"
#include "worlds/occupancy_map.h"

namespace cfswarm {
namespace {

using test::TempDir;
using test::WriteFile;

// The message of the InputError that loading `text` as a scenario throws.
std::string ErrorOf(const std::string& test, const std::string& text, std::string* path) {
  *path = WriteFile(TempDir("limits", test) / "s.yaml", text);
  try {
    LoadScenario(*path);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL("not an InputError: " << e.what());
  }
  FAIL("loaded without an error");
  return "";
}

// Loading `text` fails at `line` naming `key` and every word in `words`.
void Refused(const std::string& test, const std::string& text, int line, const std::string& key,
             std::vector<std::string> words = {}) {
  std::string path;
  const std::string message = ErrorOf(test, text, &path);
  CAPTURE(message);
  CHECK(message.rfind(path + ":" + std::to_string(line) + ": key '" + key + "'", 0) == 0);
  for (const std::string& w : words) {
    CAPTURE(w);
    CHECK(message.find(w) != std::string::npos);
  }
  CHECK(message.find('\n') == std::string::npos);
}

TEST_CASE("times past 10^7 s are refused before they become ticks (issue 16 item 3)") {
  Refused("setpoint_t",
          "vehicles:\n"
          "  - id: cf1\n"
          "    setpoints:\n"
          "      - {t: 1.0e16, pos: [0, 0, 1]}\n",
          4, "vehicles[0].setpoints[0].t", {"1e+16", "1e+07"});
  Refused("stagger",
          "swarms:\n"
          "  - formation: {type: line, count: 3, spacing: 0.5}\n"
          "    stagger: 1e16\n",
          3, "swarms[0].stagger");
  // Each time is within the limit, but the last vehicle's script would start past it.
  Refused("stagger_total",
          "swarms:\n"
          "  - formation: {type: line, count: 3, spacing: 0.5}\n"
          "    stagger: 6.0e6\n"
          "    template:\n"
          "      setpoints: [{t: 1, pos: [0, 0, 1]}]\n",
          3, "swarms[0].stagger", {"last vehicle"});
  Refused("disturbance",
          "vehicles:\n"
          "  - id: cf1\n"
          "    disturbances: [{t: 1, duration: 1e16, force: [0, 0, 1]}]\n",
          3, "vehicles[0].disturbances[0].duration");
  Refused("gust",
          "world:\n"
          "  wind: {gust: {start: 1, duration: 1e16, velocity: [1, 0, 0]}}\n"
          "vehicles: [{id: cf1}]\n",
          2, "world.wind.gust.duration");
  // Every other caller of the clock: a time out of range throws instead of casting.
  const Clock clock{1000, 0};
  CHECK(clock.TickAt(kMaxTimeS) == static_cast<Tick>(1e10));
  CHECK_THROWS_AS(clock.TickAt(1.0e16), std::out_of_range);
  CHECK_THROWS_AS(clock.TickAt(-1.0), std::out_of_range);
  CHECK_THROWS_AS(clock.TickAt(std::nan("")), std::out_of_range);
}

TEST_CASE("coordinates, gravity, wind and forces beyond their limits are refused (item 3, 6)") {
  Refused("box_far",
          "world:\n"
          "  obstacles:\n"
          "    - {box: {center: [1e19, 0, 0], size: [1, 1, 1]}}\n"
          "vehicles: [{id: cf1}]\n",
          3, "world.obstacles[0].box.center");
  Refused("spawn_far", "vehicles: [{id: cf1, spawn: [1e19, 0, 0.5]}]\n", 1, "vehicles[0].spawn");
  Refused("gravity", "world: {gravity: [0, 0, -1e300]}\nvehicles: [{id: cf1}]\n", 1,
          "world.gravity");
  Refused("wind", "world: {wind: [2000, 0, 0]}\nvehicles: [{id: cf1}]\n", 1, "world.wind");
  Refused("force",
          "vehicles:\n"
          "  - id: cf1\n"
          "    disturbances: [{t: 1, duration: 1, force: [0, 0, 1e6]}]\n",
          3, "vehicles[0].disturbances[0].force");
  // A scripted world position outside the bounds is refused, as the same set-point over DDS is.
  Refused("setpoint_outside",
          "world: {bounds: {min: [-1, -1, 0], max: [1, 1, 2]}}\n"
          "vehicles:\n"
          "  - id: cf1\n"
          "    setpoints: [{t: 1, pos: [50, 0, -3]}]\n",
          4, "vehicles[0].setpoints[0].pos", {"bounds"});
}

TEST_CASE("a key given twice and a second YAML document are refused, never half-read (item 6)") {
  Refused("dup_top", "duration: 1\nduration: 7\nvehicles: [{id: cf1}]\n", 2, "duration", {"twice"});
  Refused("dup_nested",
          "vehicles:\n"
          "  - id: cf1\n"
          "    controller: pid\n"
          "    controller: nosuch\n",
          4, "vehicles[0].controller", {"twice"});
  Refused("second_document", "duration: 1\nvehicles: [{id: cf1}]\n---\nduration: 7\n", 4,
          "(top level)", {"second YAML document"});
  // yaml-cpp's parser stalls on a stray ',' after an indented map (for ever, in LoadAll): refused
  // at the ',' (a libFuzzer finding, tests/fuzz/corpus/scenario/regression_yaml_stall_comma.yaml).
  Refused("stray_comma", "  duration: 1\n ,\nvehicles: [{id: cf1}]\n", 2, "(top level)",
          {"not valid YAML"});
  // A document marker alone, or a trailing empty document, is still one scenario.
  const std::string one = WriteFile(TempDir("limits", "one_document") / "s.yaml",
                                    "---\nduration: 2\nvehicles: [{id: cf1}]\n---\n");
  CHECK(LoadScenario(one).duration_s == 2);
}

TEST_CASE("ids must be what DDS topic names, CSV rows and the viewer carry (item 6)") {
  for (const char* bad : {"\"\"", "\"a,b\"", "\"a\\nb\"", "1cf", "cf-1", "\"cf 1\""}) {
    CAPTURE(bad);
    Refused("id", std::string("vehicles: [{id: ") + bad + "}]\n", 1, "vehicles[0].id",
            {"not a valid id", "letters, digits"});
  }
  Refused("prefix",
          "swarms:\n"
          "  - id_prefix: \"cf/\"\n"
          "    formation: {type: line, count: 2, spacing: 0.5}\n",
          2, "swarms[0].id_prefix");
  // The error shows a control character escaped, so it stays on one line.
  std::string path;
  const std::string message = ErrorOf("id_escaped", "vehicles: [{id: \"a\\nb\"}]\n", &path);
  CHECK(message.find("'a\\x0ab'") != std::string::npos);
  // Letters, digits and underscores are fine.
  const std::string good =
      WriteFile(TempDir("limits", "good_id") / "s.yaml", "vehicles: [{id: Leader_01}]\n");
  CHECK(LoadScenario(good).swarm.vehicles.front().id == "Leader_01");
}

TEST_CASE("a fractional seed is refused, a whole one kept exactly (item 6)") {
  Refused("seed", "seed: 1.5\nvehicles: [{id: cf1}]\n", 1, "seed", {"whole number"});
  const std::string good = WriteFile(TempDir("limits", "seed_good") / "s.yaml",
                                     "seed: 123456789012\nvehicles: [{id: cf1}]\n");
  CHECK(LoadScenario(good).swarm.seed == 123456789012ULL);
}

TEST_CASE("log.rate that does not divide the physics rate names the file, line and key (item 5)") {
  std::string path;
  const std::string message = ErrorOf("log_rate", "log: {rate: 3}\nvehicles: [{id: cf1}]\n", &path);
  CAPTURE(message);
  CHECK(message.rfind(path + ":1: key 'log.rate'", 0) == 0);
  CHECK(message.find("3 Hz does not divide the physics rate of 1000 Hz") != std::string::npos);
  CHECK(message.find("--log-rate") == std::string::npos);
  // The one divisibility rule, for whole and fractional rates.
  CHECK(Schedule::TicksPerPeriod(0.5, 1000) == 2000);
  CHECK(Schedule::TicksPerPeriod(250, 1000) == 4);
  CHECK(Schedule::TicksPerPeriod(3, 1000) == 0);
  CHECK(Schedule::TicksPerPeriod(2000, 1000) == 0);
  CHECK(Schedule::TicksPerPeriod(0, 1000) == 0);
  CHECK(Schedule::TicksPerPeriod(std::nan(""), 1000) == 0);
}

TEST_CASE("a .bt header's resolution must be a sane voxel size (item 3)") {
  const auto dir = TempDir("limits", "bt_res");
  for (const char* res : {"1e300", "1e-320", "0", "-0.05", "nan"}) {
    CAPTURE(res);
    const std::string path = WriteFile(
        dir / "m.bt",
        std::string("# Octomap OcTree binary file\nid OcTree\nsize 1\nres ") + res + "\ndata\n");
    CHECK_THROWS_WITH_AS(OccupancyMap::Load(path), doctest::Contains("'res'"), MapError);
  }
  CHECK_THROWS_AS(OccupancyMap::FromBoxes(1e300, {}), std::invalid_argument);
}

TEST_CASE("a world's static shapes are capped by world.max_shapes, with a message to raise it") {
  Refused("max_shapes",
          "world:\n"
          "  max_shapes: 1\n"
          "  obstacles:\n"
          "    - {box: {center: [2, 0, 0.5], size: [1, 1, 1]}}\n"
          "    - {box: {center: [-2, 0, 0.5], size: [1, 1, 1]}}\n"
          "vehicles: [{id: cf1}]\n",
          5, "world.obstacles[1]", {"max_shapes"});
  // A map listed many times counts each time (it is read once).
  std::string forests = "world:\n  max_shapes: 100000\n  obstacles:\n";
  for (int i = 0; i < 2000; ++i) forests += "    - {octomap: forest}\n";
  forests += "vehicles: [{id: cf1, spawn: [50, 50, 0.02]}]\n";
  std::string path;
  const std::string message = ErrorOf("forests", forests, &path);
  CHECK(message.find("max_shapes") != std::string::npos);
}

// The partition of a swarm is a pure function of positions, whichever sort built the order: the
// first call, whose insertion sort would be quadratic on a grid, hands over to std::sort.
TEST_CASE(
    "Partitioner: the first assignment of a large reversed grid equals brute force (item 7)") {
  const int side = 60;
  std::vector<Eigen::Vector3d> spawn;
  // Rows 0.31 m apart (not joined) of chains of 7 vehicles 0.25 m apart (each chain one cluster),
  // chains 0.85 m apart; the swarm is wider in x, so the cut runs across the chains. Listed in
  // reverse, so the cell order starts fully reversed.
  for (int i = side * side - 1; i >= 0; --i) {
    const int c = i % side, row = i / side;
    spawn.emplace_back(c * 0.25 + (c / 7) * 0.6, row * 0.31, 0.5);
  }
  std::vector<BodyState> states(spawn.size());
  for (std::size_t i = 0; i < spawn.size(); ++i) states[i].p_W = spawn[i];
  Partitioner partitioner(2, spawn);
  std::vector<int> next;
  partitioner.Assign(states, {}, &next);
  // Brute force: union all pairs under kJoinDistance, each cluster in its lowest slab.
  const int n = static_cast<int>(spawn.size());
  std::vector<int> parent(n);
  for (int i = 0; i < n; ++i) parent[i] = i;
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i];
    return i;
  };
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if ((spawn[i] - spawn[j]).norm() < Partitioner::kJoinDistance) {
        const int a = find(i), b = find(j);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
  std::vector<int> slab(n), cluster_slab(n, 1 << 30);
  for (int i = 0; i < n; ++i) {
    slab[i] = spawn[i][partitioner.axis()] > partitioner.cuts().front() ? 1 : 0;
    cluster_slab[find(i)] = std::min(cluster_slab[find(i)], slab[i]);
  }
  int moved = 0;
  for (int i = 0; i < n; ++i) {
    CHECK(next[i] == cluster_slab[find(i)]);
    moved += next[i] != slab[i];
  }
  CHECK(partitioner.axis() == 0);
  CHECK(moved > 0);  // a chain straddles the cut: the test sees the join
  // The work, counted: the first call stopped its insertion sort within the budget of 8n + 64
  // moves and sorted the rest; the next one, from the same positions, moves nothing.
  CHECK(partitioner.last_full_sort());
  CHECK(partitioner.last_insertion_moves() <= 8L * n + 64 + n);
  std::vector<int> again;
  partitioner.Assign(states, next, &again);
  CHECK_FALSE(partitioner.last_full_sort());
  CHECK(partitioner.last_insertion_moves() == 0);
  CHECK(again == next);
}

// Loading reads each profile and gains file once, however many vehicles name it: a scenario of
// 1,000 explicit vehicles and a swarm of 1,000 parses exactly the files that one vehicle does.
TEST_CASE("1,000 vehicles naming one profile and one gains file read each file once (item 7)") {
  const std::string vehicle =
      "{profile: crazyflie2_forster, controller: pid, gains: pid, estimator: complementary, "
      "setpoints: [{t: 0, pos: [0, 0, 1]}]";
  const auto scenario = [&](int explicit_vehicles, int swarm) {
    std::string text = "duration: 1\nvehicles:\n";
    for (int i = 0; i < explicit_vehicles; ++i) {
      text += "  - " + vehicle + ", id: v" + std::to_string(i) + ", spawn: [" +
              std::to_string(i % 40) + ", " + std::to_string(i / 40) + ", 0.02]}\n";
    }
    text += "swarms:\n  - {id_prefix: s, formation: {count: " + std::to_string(swarm) +
            ", spacing: 0.5, origin: [0, 100, 0.02]}, template: " + vehicle + "}}\n";
    return text;
  };
  const auto parses = [](const std::string& path, std::size_t vehicles) {
    const long before = YamlFilesParsed();
    const Scenario s = LoadScenario(path);
    CHECK(s.swarm.vehicles.size() == vehicles);
    return YamlFilesParsed() - before;
  };
  const auto dir = TempDir("limits", "reads");
  const long one = parses(WriteFile(dir / "one.yaml", scenario(1, 1)), 2);
  const long many = parses(WriteFile(dir / "many.yaml", scenario(1000, 1000)), 2000);
  // The scenario, the profile (and the profile it extends), the pid gains, the filter's file.
  CHECK(one == 5);
  CHECK(many == one);
}

}  // namespace
}  // namespace cfswarm
