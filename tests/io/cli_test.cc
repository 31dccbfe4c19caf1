// The cfswarm command line, run as a user runs it: the built binary, its exit status, its files.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "io/commands.h"
#include "tests/support/markdown.h"

namespace {

namespace fs = std::filesystem;

const char* const kHeader =
    "t,id,x,y,z,qw,qx,qy,qz,roll,pitch,yaw,vx,vy,vz,p,q,r,w0,w1,w2,w3,x_ref,y_ref,z_ref,yaw_ref,"
    "roll_cmd,pitch_cmd,yawrate_cmd,thrust_cmd,status";

fs::path TestDir(const std::string& test) {
  const fs::path dir =
      fs::temp_directory_path() / ("cfswarm_cli_" + test + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::string WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

struct Result {
  int status = -1;
  std::string out;
  std::string err;
};

// Runs `cfswarm ARGS` in the source tree (so scenarios/... resolves) with stdout and stderr in
// files of `dir`.
Result Cfswarm(const fs::path& dir, const std::string& label, const std::string& args) {
  const fs::path out = dir / (label + ".stdout"), err = dir / (label + ".stderr");
  const std::string command = "cd " + Quote(CFSWARM_SOURCE_DIR) + " && " + Quote(CFSWARM_BINARY) +
                              " " + args + " >" + Quote(out.string()) + " 2>" + Quote(err.string());
  const int rc = std::system(command.c_str());
  Result result;
  REQUIRE(rc != -1);
  REQUIRE(WIFEXITED(rc));
  result.status = WEXITSTATUS(rc);
  result.out = ReadFile(out);
  result.err = ReadFile(err);
  return result;
}

std::vector<std::string> Split(const std::string& line, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = line.find(sep, start);
    parts.push_back(line.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return parts;
    start = at + 1;
  }
}

struct Csv {
  std::string header;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  int Column(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (columns[i] == name) return static_cast<int>(i);
    }
    FAIL("no column " << name);
    return -1;
  }
};

Csv ReadCsv(const fs::path& path) {
  Csv csv;
  std::ifstream in(path);
  REQUIRE(std::getline(in, csv.header));
  csv.columns = Split(csv.header, ',');
  std::string line;
  while (std::getline(in, line)) csv.rows.push_back(Split(line, ','));
  return csv;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_CASE("cfswarm --help exits 0 and describes every command and the main options") {
  const fs::path dir = TestDir("help");
  for (const char* args : {"--help", "help", "-h"}) {
    CAPTURE(args);
    const Result r = Cfswarm(dir, "help", args);
    CHECK(r.status == 0);
    for (const char* word : {"cfswarm run SCENARIO.yaml",
                             "cfswarm bench",
                             "cfswarm view LOG.csv",
                             "cfswarm map build",
                             "cfswarm map stats",
                             "cfswarm planner",
                             "cfswarm motor-controller",
                             "--duration",
                             "--log",
                             "--log-rate",
                             "--threads",
                             "--seed",
                             "--contacts",
                             "--plot",
                             "--dds",
                             "--lockstep",
                             "--vehicles",
                             "--voxels",
                             "--height",
                             "--world",
                             "Exit status"}) {
      CAPTURE(word);
      CHECK(Contains(r.out, word));
    }
    // The hidden client of bench --dds is not offered.
    CHECK_FALSE(Contains(r.out, "dds-bench-client"));
  }
  // A command's help: its own options only.
  const Result run = Cfswarm(dir, "run_help", "run --help");
  CHECK(run.status == 0);
  for (const char* word : {"--duration", "--log-rate", "--dds-rate", "--view-host"}) {
    CAPTURE(word);
    CHECK(Contains(run.out, word));
  }
  CHECK_FALSE(Contains(run.out, "--voxels"));
  const Result version = Cfswarm(dir, "version", "--version");
  CHECK(version.status == 0);
  CHECK(Contains(version.out, "cfswarm "));
}

// Every option table of the README is one generated from the declarations, and every command's
// options are tabulated there: a new option, or a changed help text, fails here until the README
// shows it (the message prints the table to paste).
TEST_CASE("README: the option tables are the ones generated from the commands' declarations") {
  std::ostringstream out, err;
  const auto program = cfswarm::MakeProgram(CFSWARM_BINARY, out, err);
  const std::string readme = ReadFile(fs::path(CFSWARM_SOURCE_DIR) / "README.md");
  std::vector<std::string> generated;
  for (const CLI::App* command : program->Commands()) {
    if (command->get_description().empty()) continue;  // hidden
    for (const std::string& group : program->Groups(command)) {
      const std::string table = program->OptionTable(command, group);
      generated.push_back(table);
      CAPTURE(program->Path(command));
      CAPTURE(group);
      INFO("expected in README.md:\n" << table);
      CHECK(Contains(readme, table));
    }
  }
  CHECK(generated.size() >= 9);
  // The other way: no table of options in the README that no declaration makes.
  const std::string header = "| option | meaning |\n";
  for (const std::string& table : cfswarm::test::MarkdownTables(readme, header)) {
    CAPTURE(table);
    CHECK(std::find(generated.begin(), generated.end(), table) != generated.end());
  }
}

TEST_CASE("cfswarm: every command's help exits 0, and usage errors exit 2 the same way") {
  const fs::path dir = TestDir("commands");
  for (const char* command :
       {"run", "bench", "view", "map", "map build", "map stats", "planner", "motor-controller"}) {
    CAPTURE(command);
    const Result help = Cfswarm(dir, "help", std::string(command) + " --help");
    CHECK(help.status == 0);
    CHECK(Contains(help.out, "Usage:"));
    CHECK(help.err.empty());
    const Result bad = Cfswarm(dir, "bad", std::string(command) + " --bogus");
    CHECK(bad.status == 2);
    CHECK(bad.out.empty());
    CHECK(bad.err.rfind("cfswarm " + std::string(command) + ": ", 0) == 0);
    CHECK(Contains(bad.err, "'--bogus'"));
    CHECK(Contains(bad.err, "Try 'cfswarm " + std::string(command) + " --help'."));
  }
  // Numbers out of range and values that are not numbers name the option and quote the value.
  for (const char* args :
       {"planner --height -1", "motor-controller --timeout x", "bench --vehicles 10,x",
        "view log.csv --rate 0", "run scenarios/hover.yaml --seed 1.5",
        "run scenarios/hover.yaml --port 8"}) {
    CAPTURE(args);
    const Result r = Cfswarm(dir, "range", args);
    CHECK(r.status == 2);
    CHECK(Contains(r.err, "--"));
    CHECK(Contains(r.err, "Try 'cfswarm "));
  }
  // Options that only mean something with another.
  CHECK(Contains(Cfswarm(dir, "needs", "run scenarios/hover.yaml --domain 3").err,
                 "--domain requires --dds"));
  CHECK(Contains(Cfswarm(dir, "needs", "bench --rate 50").err, "--rate requires --dds"));
  CHECK(Cfswarm(dir, "excludes", "bench --dds --voxels 10").status == 2);
  CHECK(Cfswarm(dir, "one", "bench --dds --vehicles 10,20").status == 2);
  CHECK(Cfswarm(dir, "map", "map").status == 2);
  CHECK(Contains(Cfswarm(dir, "map", "map frobnicate").err, "'frobnicate'"));
}

TEST_CASE("cfswarm: usage errors exit 2 with a message naming the problem") {
  const fs::path dir = TestDir("usage");
  SUBCASE("an unknown option") {
    const Result r = Cfswarm(dir, "option", "run scenarios/hover.yaml --bogus");
    CHECK(r.status == 2);
    CHECK(Contains(r.err, "--bogus"));
  }
  SUBCASE("an unknown command") {
    const Result r = Cfswarm(dir, "command", "fly scenarios/hover.yaml");
    CHECK(r.status == 2);
    CHECK(Contains(r.err, "fly"));
  }
  SUBCASE("no command") { CHECK(Cfswarm(dir, "none", "").status == 2); }
  SUBCASE("an option without its value") {
    const Result r = Cfswarm(dir, "value", "run scenarios/hover.yaml --duration");
    CHECK(r.status == 2);
    CHECK(Contains(r.err, "--duration"));
  }
  SUBCASE("a value that is not a number") {
    const Result r = Cfswarm(dir, "number", "run scenarios/hover.yaml --duration soon");
    CHECK(r.status == 2);
    CHECK(Contains(r.err, "--duration"));
    CHECK(Contains(r.err, "'soon'"));
  }
  SUBCASE("a second scenario") {
    const Result r = Cfswarm(dir, "second", "run scenarios/hover.yaml scenarios/hover.yaml");
    CHECK(r.status == 2);
    CHECK(Contains(r.err, "unexpected argument"));
  }
  SUBCASE("run without a scenario") {
    const Result r = Cfswarm(dir, "scenario", "run --duration 1");
    CHECK(r.status == 2);
    CHECK(Contains(r.err, "scenario"));
  }
}

// Issue 16, items 1 and 2: yaml-cpp's own exceptions (a complex key, a stray tag) and a folder
// where a file is expected. Whatever the loaders say, every command exits 2 naming the file, and
// nothing aborts or prints only libstdc++'s words.
TEST_CASE("cfswarm: input that cannot be read exits 2 naming the file, never aborts") {
  const fs::path dir = TestDir("unreadable");
  const std::string log = (dir / "log.csv").string();
  REQUIRE(Cfswarm(dir, "log", "run scenarios/hover.yaml --duration 0.1 --quiet --log " + Quote(log))
              .status == 0);
  const std::string complex_key = WriteFile(dir / "complex.yaml", "? [a]\n: 1\n");
  const std::string stray_tag = WriteFile(dir / "tag.yaml", "duration: 1\n!igure_eight: 3\n");
  const std::string folder = (dir / "folder.yaml").string();
  fs::create_directories(folder);
  for (const std::string& bad : {complex_key, stray_tag, folder}) {
    for (const std::string& args :
         {"run " + Quote(bad) + " --quiet",
          "view " + Quote(log) + " --world " + Quote(bad) + " -o " +
              Quote((dir / "v.html").string()),
          "map build " + Quote(bad) + " -o " + Quote((dir / "m.bt").string()),
          "bench --scenario " + Quote(bad) + " --vehicles 1 --threads 1 --seconds 0.01"}) {
      CAPTURE(args);
      const Result r = Cfswarm(dir, "bad", args);
      CAPTURE(r.err);
      CHECK(r.status == 2);
      CHECK(Contains(r.err, bad));
      CHECK(r.err.rfind("cfswarm", 0) == 0);
      CHECK_FALSE(Contains(r.err, "terminate called"));
    }
  }
}

TEST_CASE("cfswarm run: a missing scenario file exits 2 naming it") {
  const Result r = Cfswarm(TestDir("missing"), "run", "run scenarios/nosuch.yaml --quiet");
  CHECK(r.status == 2);
  CHECK(Contains(r.err, "scenarios/nosuch.yaml"));
}

TEST_CASE("cfswarm run: a bad scenario exits 2 and prints file:line and the key") {
  const fs::path dir = TestDir("bad_scenario");
  const std::string path = WriteFile(dir / "bad.yaml",
                                     "duration: 1\n"
                                     "vehicles:\n"
                                     "  - id: cf1\n"
                                     "    controller: lqr\n");
  const Result r = Cfswarm(dir, "run", "run " + Quote(path) + " --quiet");
  CHECK(r.status == 2);
  CAPTURE(r.err);
  CHECK(Contains(r.err, path + ":4:"));
  CHECK(Contains(r.err, "vehicles[0].controller"));
  CHECK(Contains(r.err, "'lqr'"));
}

TEST_CASE("cfswarm run hover.yaml --duration 6 --log-rate 10: 61 rows at t = 0, 0.1, ..., 6") {
  const fs::path dir = TestDir("hover_log");
  const std::string log = (dir / "hover.csv").string();
  const Result r = Cfswarm(
      dir, "run",
      "run scenarios/hover.yaml --duration 6 --log " + Quote(log) + " --log-rate 10 --threads 1");
  REQUIRE(r.status == 0);
  const Csv csv = ReadCsv(log);
  CHECK(csv.header == kHeader);
  REQUIRE(csv.rows.size() == 61);
  const int z = csv.Column("z"), z_ref = csv.Column("z_ref"), status = csv.Column("status");
  for (int k = 0; k <= 60; ++k) {
    CAPTURE(k);
    const auto& row = csv.rows[k];
    REQUIRE(row.size() == csv.columns.size());
    // t is k / 10 exactly, written in its shortest form ("0.3", not 0.30000000000000004).
    CHECK(std::strtod(row[0].c_str(), nullptr) == k / 10.0);
    const std::size_t dot = row[0].find('.');
    CHECK((dot == std::string::npos || row[0].size() - dot == 2));
    CHECK(row[1] == "cf1");
    CHECK(row[status] == "ok");
    // The set-point (0, 0, 1) comes at t = 5 s; before it the vehicle rests and has no reference.
    if (k < 50) {
      CHECK(row[z_ref].empty());
      CHECK(std::strtod(row[z].c_str(), nullptr) == doctest::Approx(0.015).epsilon(1e-3));
    }
    if (k > 50) CHECK(row[z_ref] == "1");
  }
  // One second after the set-point it has left the ground.
  CHECK(std::strtod(csv.rows[60][z].c_str(), nullptr) > 0.03);
}

TEST_CASE("cfswarm run: the estimator scenario adds roll_est,pitch_est,yaw_est after yaw_ref") {
  const fs::path dir = TestDir("estimator_log");
  const std::string log = (dir / "est.csv").string();
  const Result r = Cfswarm(dir, "run",
                           "run scenarios/hover_estimator.yaml --duration 1 --quiet --threads 1 "
                           "--log " +
                               Quote(log));
  REQUIRE(r.status == 0);
  const Csv csv = ReadCsv(log);
  std::string expected = kHeader;
  expected.insert(expected.find(",roll_cmd"), ",roll_est,pitch_est,yaw_est");
  CHECK(csv.header == expected);
  // 100 Hz by default: ticks 0, 10, ..., 1000.
  CHECK(csv.rows.size() == 101);
}

TEST_CASE("cfswarm run: --log-rate 3 does not divide 1000 Hz and exits 2") {
  const fs::path dir = TestDir("log_rate");
  const Result r = Cfswarm(dir, "run",
                           "run scenarios/hover.yaml --duration 1 --quiet --log-rate 3 --log " +
                               Quote((dir / "x.csv").string()));
  CHECK(r.status == 2);
  CHECK(Contains(r.err, "--log-rate"));
  CHECK(Contains(r.err, "1000"));
}

TEST_CASE("cfswarm run: --log-vehicles with an unknown id exits 2 naming it") {
  const fs::path dir = TestDir("log_vehicles");
  const Result r = Cfswarm(dir, "run",
                           "run scenarios/hover.yaml --duration 1 --quiet --log-vehicles cf1,cf9 "
                           "--log " +
                               Quote((dir / "x.csv").string()));
  CHECK(r.status == 2);
  CHECK(Contains(r.err, "'cf9'"));
}

TEST_CASE("cfswarm run --plot writes a PNG") {
  const char* env = std::getenv("CFSWARM_PYTHON");
  const std::string python = env && *env ? env : "/usr/bin/python3";
  if (std::system((Quote(python) + " -c 'import matplotlib' >/dev/null 2>&1").c_str()) != 0) {
    MESSAGE("skipped: " << python << " has no matplotlib");
    return;
  }
  const fs::path dir = TestDir("plot");
  const fs::path png = dir / "hover.png";
  const Result r = Cfswarm(
      dir, "run",
      "run scenarios/hover.yaml --duration 6 --quiet --threads 1 --plot " + Quote(png.string()));
  CAPTURE(r.err);
  REQUIRE(r.status == 0);
  const std::string bytes = ReadFile(png);
  REQUIRE(bytes.size() > 8);
  CHECK(bytes.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST_CASE(
    "cfswarm run --seed: the same seed gives a byte-identical log, another seed another log") {
  const fs::path dir = TestDir("seed");
  auto run = [&](const std::string& label, int seed) {
    const std::string log = (dir / (label + ".csv")).string();
    const Result r = Cfswarm(dir, label,
                             "run scenarios/hover_estimator.yaml --duration 2 --quiet --threads 1 "
                             "--seed " +
                                 std::to_string(seed) + " --log " + Quote(log));
    REQUIRE(r.status == 0);
    return ReadFile(log);
  };
  const std::string a = run("seed1a", 1);
  const std::string b = run("seed1b", 1);
  const std::string c = run("seed5", 5);
  REQUIRE(a.size() > 1000);
  CHECK(a == b);
  CHECK(a != c);
}

TEST_CASE("cfswarm run --threads 1 and --threads 2 write byte-identical logs of swarm_hover") {
  const fs::path dir = TestDir("threads");
  auto run = [&](int threads) {
    const std::string log = (dir / ("threads" + std::to_string(threads) + ".csv")).string();
    const Result r = Cfswarm(dir, "threads" + std::to_string(threads),
                             "run scenarios/swarm_hover.yaml --duration 3 --quiet --threads " +
                                 std::to_string(threads) + " --log " + Quote(log));
    REQUIRE(r.status == 0);
    return ReadFile(log);
  };
  const std::string one = run(1);
  const std::string two = run(2);
  // 50 Hz (the scenario's log.rate) x 3 s, 25 vehicles: 151 ticks x 25 rows and the header.
  CHECK(std::count(one.begin(), one.end(), '\n') == 151 * 25 + 1);
  CHECK(one == two);
}

// Both ids of a contacts row, in either order.
bool HasPair(const Csv& csv, const std::string& a, const std::string& b) {
  for (const auto& row : csv.rows) {
    if (row.size() < 3) continue;
    if ((row[1] == a && row[2] == b) || (row[1] == b && row[2] == a)) return true;
  }
  return false;
}

TEST_CASE("cfswarm run --contacts: two drones sent to each other position collide") {
  const fs::path dir = TestDir("contacts_swap");
  // Foerster's rotor constants (fast sideways flight) with the hover PWM that matches them.
  const std::string scenario = WriteFile(dir / "swap.yaml", R"(duration: 8
vehicles:
  - id: cfA
    profile: crazyflie2_forster
    controller_params: {altitude: {hover_pwm: 5732}}
    spawn: [0, 0, 0.015]
    setpoints: [{t: 0.0, pos: [0, 0, 1]}, {t: 4.0, pos: [0.3, 0, 1]}]
  - id: cfB
    profile: crazyflie2_forster
    controller_params: {altitude: {hover_pwm: 5732}}
    spawn: [0.3, 0, 0.015]
    setpoints: [{t: 0.0, pos: [0.3, 0, 1]}, {t: 4.0, pos: [0, 0, 1]}]
)");
  const std::string contacts = (dir / "contacts.csv").string();
  const Result r = Cfswarm(
      dir, "run", "run " + Quote(scenario) + " --quiet --threads 1 --contacts " + Quote(contacts));
  REQUIRE(r.status == 0);
  const Csv csv = ReadCsv(contacts);
  CHECK(csv.header == "t,a,b,impulse,x,y,z,crash");
  CHECK(HasPair(csv, "cfA", "cfB"));
}

TEST_CASE(
    "cfswarm run --contacts: a drone dropped onto a resting one hits it after the free fall") {
  const fs::path dir = TestDir("contacts_stack");
  // Motors off (motor_speeds without entries). The top box falls from a CoG height of 0.2 m
  // until its bottom (0.2 - 0.015) meets the bottom box's top (0.03): 0.155 m.
  const std::string scenario = WriteFile(dir / "stack.yaml", R"(duration: 0.5
vehicles:
  - {id: bottom, controller: motor_speeds, spawn: [0, 0, 0.015]}
  - {id: top, controller: motor_speeds, spawn: [0, 0, 0.2]}
)");
  const std::string contacts = (dir / "contacts.csv").string();
  const Result r = Cfswarm(
      dir, "run", "run " + Quote(scenario) + " --quiet --threads 1 --contacts " + Quote(contacts));
  REQUIRE(r.status == 0);
  const Csv csv = ReadCsv(contacts);
  CHECK(csv.header == "t,a,b,impulse,x,y,z,crash");
  const std::vector<std::string>* hit = nullptr;
  for (const auto& row : csv.rows) {
    if (row.size() == 8 && row[1] == "bottom" && row[2] == "top") {
      hit = &row;
      break;
    }
  }
  REQUIRE(hit != nullptr);
  const double fall_s = std::sqrt(2 * 0.155 / 9.81);
  CHECK(std::strtod((*hit)[0].c_str(), nullptr) == doctest::Approx(fall_s).epsilon(0.02));
  // The contact point lies on the plane between the boxes, 3 cm up.
  CHECK(std::strtod((*hit)[6].c_str(), nullptr) == doctest::Approx(0.03).epsilon(0.05));
  // Stopping 0.027 kg falling at sqrt(2 g h) = 1.74 m/s takes an impulse of about m v; the
  // speed change is over the 1 m/s crash threshold.
  const double momentum = 0.027 * 9.81 * fall_s;
  const double impulse = std::strtod((*hit)[3].c_str(), nullptr);
  CHECK(impulse > 0.5 * momentum);
  CHECK(impulse < 2.0 * momentum);
  CHECK((*hit)[7] == "1");
}

}  // namespace

TEST_CASE("bench --estimators: one case per estimator, named in the table and the JSON") {
  const fs::path dir = TestDir("estimators");
  const std::string json = (dir / "bench.json").string();
  const Result r = Cfswarm(dir, "estimators",
                           "bench --scenario scenarios/swarm_1000_kalman.yaml --vehicles 100 "
                           "--threads 1 --seconds 0.01 --estimators none,kalman --json " +
                               Quote(json));
  REQUIRE_MESSAGE(r.status == 0, r.err);
  // Each case's row (aerodynamics and start as the scenario has them), and the CPU of its
  // estimate stage (the second stage column).
  std::map<std::string, double> estimate_us;
  std::istringstream lines(r.out);
  std::string line;
  bool stages = false;
  while (std::getline(lines, line)) {
    if (Contains(line, "by stage")) stages = true;
    std::istringstream fields(line);
    std::string name, aero, start;
    int vehicles = 0, threads = 0, voxels = -1;
    double sense = 0, estimate = 0;
    if (stages &&
        fields >> name >> vehicles >> threads >> voxels >> aero >> start >> sense >> estimate) {
      CHECK(aero == "off");
      CHECK(start == "air");
      CHECK(vehicles == 100);
      estimate_us[name] = estimate;
    }
  }
  REQUIRE(estimate_us.size() == 2);
  REQUIRE(estimate_us.count("none") == 1);
  REQUIRE(estimate_us.count("kalman") == 1);
  CHECK(estimate_us["kalman"] > estimate_us["none"]);
  const std::string text = ReadFile(json);
  CHECK(Contains(text, "\"estimator\": \"none\""));
  CHECK(Contains(text, "\"estimator\": \"kalman\""));
  // A name that is not a registered estimator is refused before any case runs.
  const Result bad = Cfswarm(dir, "estimators_bad", "bench --estimators kalmann");
  CHECK(bad.status == 2);
  CHECK(Contains(bad.err, "kalmann"));
}

TEST_CASE("bench --soak: a row per interval with its columns, then a summary") {
  const fs::path dir = TestDir("soak");
  const Result r = Cfswarm(dir, "soak", "bench --soak --vehicles 2 --seconds 0.4 --every 0.2");
  REQUIRE(r.status == 0);
  for (const char* column :
       {"sim_s", "wall_s", "rtf", "rtf_total", "rss_mib", "rss_hwm_mib", "ok", "crashed"}) {
    CHECK(Contains(r.out, column));
  }
  // Two rows (0.2 and 0.4 s), two vehicles ok in each, then the summary.
  std::istringstream lines(r.out);
  std::string line;
  int rows = 0;
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    double sim_s = 0, wall_s = 0, rtf = 0, rtf_total = 0, rss = 0, hwm = 0;
    int ok = -1;
    if (fields >> sim_s >> wall_s >> rtf >> rtf_total >> rss >> hwm >> ok) {
      ++rows;
      CHECK(sim_s == doctest::Approx(0.2 * rows));
      CHECK(rss > 0);
      CHECK(hwm >= rss);
      CHECK(ok == 2);
    }
  }
  CHECK(rows == 2);
  CHECK(Contains(r.out, "summary: 0.4 simulated s"));
  CHECK(Contains(r.out, "2 of 2 vehicles ok"));
  CHECK(Cfswarm(dir, "soak_dds", "bench --soak --dds").status == 2);
  CHECK(Cfswarm(dir, "soak_every", "bench --every 1").status == 2);
}
