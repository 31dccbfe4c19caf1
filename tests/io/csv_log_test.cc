#include "io/csv_log.h"

#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/input_error.h"
#include "io/scenario.h"

namespace cfswarm {
namespace {

namespace fs = std::filesystem;

fs::path TestDir(const std::string& test) {
  const fs::path dir =
      fs::temp_directory_path() / ("cfswarm_csv_" + test + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = line.find(',', start);
    parts.push_back(line.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return parts;
    start = at + 1;
  }
}

std::vector<std::vector<std::string>> ReadRows(const std::string& path, std::string* header) {
  std::ifstream in(path);
  std::getline(in, *header);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) rows.push_back(Split(line));
  return rows;
}

double Parse(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Three vehicles listed out of natural order, each with a different stack.
constexpr const char* kMixed = R"(
vehicles:
  - id: cf10
    controller: motor_speeds
    spawn: [1.0, 0, 0.015]
    motor_speeds: [{t: 0.0, omega: [1000, 1000, 1000, 1000]}]
  - id: cf2
    estimator: complementary
    spawn: [0.5, 0, 0.015]
    setpoints: [{t: 0.0, pos: [0.5, 0, 1]}]
  - id: cf1
    spawn: [0, 0, 0.015]
    setpoints: [{t: 0.0, pos: [0, 0, 1]}]
)";

TEST_CASE(
    "CsvLog: one row per vehicle per written tick, in natural id order, columns of the stacks "
    "present") {
  const fs::path dir = TestDir("rows");
  Scenario scenario = LoadScenario(WriteFile(dir / "mixed.yaml", kMixed));
  Swarm swarm(std::move(scenario.swarm), 1);
  const std::string path = (dir / "log.csv").string();
  std::vector<BodyState> last(3);
  {
    CsvLog log(path, swarm, {0, 1, 2});
    for (int k = 0; k <= 200; ++k) {
      if (k % 50 == 0) {
        log.Write(swarm);
        for (int i = 0; i < 3; ++i) last[i] = swarm.state(i);
      }
      if (k < 200) swarm.Step();
    }
  }
  std::string header;
  const auto rows = ReadRows(path, &header);
  CHECK(header ==
        "t,id,x,y,z,qw,qx,qy,qz,roll,pitch,yaw,vx,vy,vz,p,q,r,w0,w1,w2,w3,x_ref,y_ref,z_ref,"
        "yaw_ref,roll_est,pitch_est,yaw_est,roll_cmd,pitch_cmd,yawrate_cmd,thrust_cmd,w_cmd0,"
        "w_cmd1,w_cmd2,w_cmd3,status");
  const std::size_t columns = Split(header).size();
  REQUIRE(rows.size() == 5 * 3);
  const char* ids[] = {"cf1", "cf2", "cf10"};
  for (std::size_t r = 0; r < rows.size(); ++r) {
    CAPTURE(r);
    const auto& row = rows[r];
    REQUIRE(row.size() == columns);
    CHECK(row[0] == rows[r - r % 3][0]);  // one time per tick
    CHECK(Parse(row[0]) == static_cast<double>(r / 3 * 50) / 1000.0);
    CHECK(row[1] == ids[r % 3]);
    const bool is_cf2 = r % 3 == 1, is_cf10 = r % 3 == 2;
    // Estimate only for the vehicle with an estimator; CrazyS telemetry only for CrazyS vehicles;
    // rotor commands only for the open-loop one; a reference only where there is a set-point.
    CHECK(row[26].empty() == !is_cf2);
    CHECK(row[29].empty() == is_cf10);
    CHECK(row[33].empty() == !is_cf10);
    // The set-point of tick 0 shows from the first step on.
    if (r >= 3) CHECK(row[22].empty() == is_cf10);
    CHECK(row[37] == "ok");
  }
  // Shortest exact form: the numbers read back bit for bit.
  for (int i = 0; i < 3; ++i) {
    CAPTURE(i);
    const auto& row = rows[12 + i];
    CHECK(Parse(row[2]) == last[i].p_W.x());
    CHECK(Parse(row[4]) == last[i].p_W.z());
    CHECK(Parse(row[5]) == last[i].q_WB.w());
    CHECK(Parse(row[14]) == last[i].v_W.z());
  }
  CHECK(Parse(rows[14][33]) == 1000);
  CHECK(Parse(rows[12][24]) == 1);
}

TEST_CASE("CsvLog: a log of vehicles without an estimator has no estimate columns") {
  const fs::path dir = TestDir("no_estimator");
  Scenario scenario = LoadScenario(WriteFile(dir / "mixed.yaml", kMixed));
  Swarm swarm(std::move(scenario.swarm), 1);
  const std::string path = (dir / "log.csv").string();
  {
    CsvLog log(path, swarm, {0});  // cf1 alone
    log.Write(swarm);
  }
  std::string header;
  const auto rows = ReadRows(path, &header);
  CHECK(header ==
        "t,id,x,y,z,qw,qx,qy,qz,roll,pitch,yaw,vx,vy,vz,p,q,r,w0,w1,w2,w3,x_ref,y_ref,z_ref,"
        "yaw_ref,roll_cmd,pitch_cmd,yawrate_cmd,thrust_cmd,status");
  REQUIRE(rows.size() == 1);
  CHECK(rows[0][1] == "cf1");
}

TEST_CASE("CsvLog: a file that cannot be written is an InputError naming it") {
  const fs::path dir = TestDir("unwritable");
  Scenario scenario = LoadScenario(WriteFile(dir / "mixed.yaml", kMixed));
  Swarm swarm(std::move(scenario.swarm), 1);
  const std::string path = (dir / "no_such_folder" / "log.csv").string();
  CHECK_THROWS_WITH_AS(CsvLog(path, swarm, {0}), doctest::Contains(path.c_str()), InputError);
}

// The ids of the rows of the first logged tick, joined by commas.
std::string FirstTickIds(const std::string& path) {
  std::string header;
  const auto rows = ReadRows(path, &header);
  std::string ids;
  for (const auto& row : rows) {
    if (row.size() < 2 || row[0] != rows.front()[0]) break;
    ids += (ids.empty() ? "" : ",") + row[1];
  }
  return ids;
}

int Run(const std::string& args) {
  const int rc = std::system((Quote(CFSWARM_BINARY) + " " + args + " 2>/dev/null").c_str());
  REQUIRE(WIFEXITED(rc));
  return WEXITSTATUS(rc);
}

TEST_CASE(
    "cfswarm run: rows are in natural id order whatever the order of log.vehicles or "
    "--log-vehicles") {
  const fs::path dir = TestDir("cli_order");
  const std::string scenario =
      WriteFile(dir / "order.yaml", std::string("log: {vehicles: [cf10, cf2]}\n") + kMixed);
  const std::string log_a = (dir / "a.csv").string(), log_b = (dir / "b.csv").string();
  const std::string log_c = (dir / "c.csv").string();
  REQUIRE(Run("run " + Quote(scenario) + " --duration 0.1 --threads 1 --log " + Quote(log_a)) == 0);
  CHECK(FirstTickIds(log_a) == "cf2,cf10");
  REQUIRE(Run("run " + Quote(scenario) +
              " --duration 0.1 --threads 1 --log-vehicles cf10,cf1 --log " + Quote(log_b)) == 0);
  CHECK(FirstTickIds(log_b) == "cf1,cf10");
  // Naming a vehicle twice logs it once.
  REQUIRE(Run("run " + Quote(scenario) +
              " --duration 0.1 --threads 1 --log-vehicles cf2,cf2 --log " + Quote(log_c)) == 0);
  CHECK(FirstTickIds(log_c) == "cf2");
}

}  // namespace
}  // namespace cfswarm

namespace cfswarm {
namespace {

TEST_CASE("CsvLog: the log's columns are unique, whatever controllers are mixed") {
  const auto dir =
      std::filesystem::temp_directory_path() / ("cfswarm_columns_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string scenario = (dir / "mixed.yaml").string();
  std::ofstream(scenario) << "vehicles:\n"
                             "  - {id: a, controller: crazys, estimator: complementary}\n"
                             "  - {id: b, controller: pid, spawn: [1, 0, 0.015]}\n"
                             "  - {id: c, controller: mellinger, spawn: [2, 0, 0.015]}\n"
                             "  - {id: d, controller: motor_speeds, spawn: [3, 0, 0.015]}\n";
  const std::string log = (dir / "mixed.csv").string();
  const std::string command =
      std::string(CFSWARM_BINARY) + " run " + scenario + " --duration 0.1 --quiet --log " + log;
  REQUIRE(std::system(command.c_str()) == 0);
  std::ifstream in(log);
  std::string header;
  std::getline(in, header);
  std::vector<std::string> columns;
  std::stringstream stream(header);
  for (std::string column; std::getline(stream, column, ',');) columns.push_back(column);
  std::vector<std::string> sorted = columns;
  std::sort(sorted.begin(), sorted.end());
  CHECK(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end());
  CHECK(std::find(columns.begin(), columns.end(), "thrust_cmd") != columns.end());  // crazys, PWM
  CHECK(std::find(columns.begin(), columns.end(), "thrust_N") != columns.end());  // pid, mellinger
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cfswarm
