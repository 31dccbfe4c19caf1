// OctoMap obstacle maps: built maps hold exactly the cells of their geometry, survive a .bt and a
// .ot round trip, reject bad files with the file's name, and `cfswarm map` reports bad
// descriptions with file, line and key.
#include <doctest/doctest.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTreeStamped.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "io/map_tool.h"
#include "worlds/map_builder.h"
#include "worlds/occupancy_map.h"

namespace cfswarm {
namespace {

namespace fs = std::filesystem;

using Cell = std::array<long, 3>;

fs::path TestDir(const std::string& test) {
  fs::path dir =
      fs::temp_directory_path() / ("cfswarm_map_" + test + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

void WriteBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// Writes `text` (without the newline that follows R"( , so line 1 is the first line written).
std::string WriteText(const fs::path& path, std::string text) {
  if (!text.empty() && text.front() == '\n') text.erase(0, 1);
  std::ofstream(path) << text;
  return path.string();
}

// Every occupied leaf split into cells of the resolution, as integer cell indices (cell i spans
// [i, i + 1) * resolution).
std::set<Cell> Cells(const OccupancyMap& map) {
  const double res = map.resolution();
  std::set<Cell> cells;
  for (const OccupiedVoxel& v : map.OccupiedLeaves()) {
    const long n = std::lround(v.size_m / res);
    Cell lo;
    for (int a = 0; a < 3; ++a) lo[a] = std::lround((v.center_W[a] - v.size_m / 2) / res);
    for (long i = 0; i < n; ++i)
      for (long j = 0; j < n; ++j)
        for (long k = 0; k < n; ++k) cells.insert({lo[0] + i, lo[1] + j, lo[2] + k});
  }
  return cells;
}

// The cells whose centres lie inside one of the boxes, by brute force over their bounds.
std::set<Cell> ExpectedCells(double res, const std::vector<MapBox>& boxes) {
  std::set<Cell> cells;
  for (const auto& [lo, hi] : boxes) {
    Cell first, last;
    for (int a = 0; a < 3; ++a) {
      first[a] = static_cast<long>(std::floor(lo[a] / res)) - 1;
      last[a] = static_cast<long>(std::floor(hi[a] / res)) + 1;
    }
    for (long i = first[0]; i <= last[0]; ++i)
      for (long j = first[1]; j <= last[1]; ++j)
        for (long k = first[2]; k <= last[2]; ++k) {
          const Eigen::Vector3d c = (Eigen::Vector3d(i, j, k).array() + 0.5) * res;
          if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all())
            cells.insert({i, j, k});
        }
  }
  return cells;
}

// Two cell-aligned boxes and one whose faces fall between cell centres.
const double kRes = 0.05;
const std::vector<MapBox> kBoxes = {
    {Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.8, 0.4, 0.4)},
    {Eigen::Vector3d(-0.6, -0.6, 0.0), Eigen::Vector3d(-0.2, -0.2, 1.2)},
    {Eigen::Vector3d(-0.33, 0.12, 0.51), Eigen::Vector3d(0.27, 0.61, 0.77)},
};

std::string LoadError(const std::string& path) {
  try {
    OccupancyMap::Load(path);
  } catch (const MapError& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL("not a MapError: " << e.what());
    return "";
  }
  FAIL("loaded without an error: " << path);
  return "";
}

void CheckNamesFile(const std::string& message, const std::string& path) {
  CAPTURE(message);
  CHECK(message.rfind(path + ": ", 0) == 0);
  CHECK(message.find('\n') == std::string::npos);
}

struct ToolResult {
  int status;
  std::string out, err;
};

ToolResult Tool(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int status = RunMapTool(args, out, err);
  return {status, out.str(), err.str()};
}

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Runs the built `cfswarm ARGS` with stdout and stderr in files of `dir`.
ToolResult Binary(const fs::path& dir, const std::string& args) {
  const fs::path out = dir / "binary.stdout", err = dir / "binary.stderr";
  const std::string command =
      Quote(CFSWARM_BINARY) + " " + args + " >" + Quote(out.string()) + " 2>" + Quote(err.string());
  const int rc = std::system(command.c_str());
  REQUIRE(rc != -1);
  REQUIRE(WIFEXITED(rc));
  return {WEXITSTATUS(rc), ReadBytes(out), ReadBytes(err)};
}

std::string Shipped(const std::string& name) {
  return (fs::path(CFSWARM_SOURCE_DIR) / "worlds" / "maps" / name).string();
}

TEST_CASE("a map from boxes holds exactly the cells whose centres lie in the boxes") {
  const OccupancyMap map = OccupancyMap::FromBoxes(kRes, kBoxes);
  const std::set<Cell> expected = ExpectedCells(kRes, kBoxes);
  // 16*8*8 + 8*8*24 + the unaligned box's 12*10*5 (x 12 centres -0.325..0.225, y 10, z 5).
  CHECK(expected.size() == 1024 + 1536 + 600);
  CHECK(Cells(map) == expected);
  for (const Cell& c : expected) {
    const Eigen::Vector3d centre = (Eigen::Vector3d(c[0], c[1], c[2]).array() + 0.5) * kRes;
    REQUIRE(map.IsOccupied(centre));
  }
  const MapStats stats = map.Stats();
  CHECK(stats.resolution_m == kRes);
  CHECK(stats.occupied_volume_m3 ==
        doctest::Approx(static_cast<double>(expected.size()) * std::pow(kRes, 3)));
  // Bounds of the occupied cubes: the aligned boxes' faces, and the unaligned box's outer cells.
  CHECK(stats.min_W.x() == doctest::Approx(-0.6));
  CHECK(stats.min_W.z() == doctest::Approx(0.0));
  CHECK(stats.max_W.x() == doctest::Approx(0.8));
  CHECK(stats.max_W.y() == doctest::Approx(0.6));
  CHECK(stats.max_W.z() == doctest::Approx(1.2));
  // Pruning merged cells: fewer leaves than cells.
  CHECK(stats.occupied_leaves < expected.size() / 4);
  CHECK(stats.leaves >= stats.occupied_leaves);
  CHECK(stats.nodes > stats.leaves);
  CHECK(stats.memory_bytes > 0);

  // A centre on a face counts as inside (0.25 m cells: the centres are exact in binary).
  const OccupancyMap faces = OccupancyMap::FromBoxes(
      0.25, {{Eigen::Vector3d::Constant(0.125), Eigen::Vector3d::Constant(0.375)}});
  CHECK(Cells(faces).size() == 8);
}

TEST_CASE("pruned map leaves report their larger size") {
  // An 8 x 8 x 8 block of 0.1 m cells aligned to the octree is one leaf of 0.8 m.
  const OccupancyMap block =
      OccupancyMap::FromBoxes(0.1, {{Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(0.8)}});
  const auto leaves = block.OccupiedLeaves();
  REQUIRE(leaves.size() == 1);
  CHECK(leaves[0].size_m == doctest::Approx(0.8));
  CHECK((leaves[0].center_W - Eigen::Vector3d::Constant(0.4)).norm() < 1e-12);
  CHECK(block.Stats().occupied_volume_m3 == doctest::Approx(0.512));
  CHECK(block.IsOccupied(Eigen::Vector3d(0.79, 0.01, 0.5)));
  CHECK_FALSE(block.IsOccupied(Eigen::Vector3d(0.81, 0.01, 0.5)));

  // A 7 x 7 x 7 block of cells 0..6: per axis an aligned run of 4 (cells 0..3), of 2 (4, 5) and a
  // single cell (6), so leaves of 0.4, 0.2 and 0.1 m; each is resolution * 2^k on its own grid.
  const OccupancyMap mixed =
      OccupancyMap::FromBoxes(0.1, {{Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(0.7)}});
  std::set<int> sizes;
  for (const OccupiedVoxel& v : mixed.OccupiedLeaves()) {
    const double cells = v.size_m / 0.1;
    const int level = static_cast<int>(std::lround(std::log2(cells)));
    CHECK(cells == doctest::Approx(std::pow(2.0, level)));
    for (int a = 0; a < 3; ++a) {
      const double corner = (v.center_W[a] - v.size_m / 2) / v.size_m;
      CHECK(corner == doctest::Approx(std::round(corner)));
    }
    sizes.insert(level);
  }
  CHECK(sizes == std::set<int>{0, 1, 2});
  CHECK(Cells(mixed).size() == 343);
}

TEST_CASE("IsOccupied agrees with the map's boxes on a grid of probe points") {
  const OccupancyMap built = OccupancyMap::FromBoxes(kRes, kBoxes);
  const fs::path dir = TestDir("probe");
  built.Save((dir / "probe.bt").string());
  const OccupancyMap loaded = OccupancyMap::Load((dir / "probe.bt").string());
  // Half a cell inside a box, a point's cell centre is inside too; half a cell outside every box,
  // it is outside. Points nearer a face than that are skipped.
  const double margin = kRes / 2 + 1e-9;
  int inside = 0, outside = 0;
  for (double x = -0.8; x <= 1.0; x += 0.0273) {
    for (double y = -0.8; y <= 0.8; y += 0.0291) {
      for (double z = -0.2; z <= 1.4; z += 0.0337) {
        const Eigen::Vector3d p(x, y, z);
        bool deep = false, far = true;
        for (const auto& [lo, hi] : kBoxes) {
          deep = deep || ((p.array() > lo.array() + margin).all() &&
                          (p.array() < hi.array() - margin).all());
          far = far && ((p.array() < lo.array() - margin).any() ||
                        (p.array() > hi.array() + margin).any());
        }
        if (!deep && !far) continue;
        CAPTURE(p.transpose());
        REQUIRE(built.IsOccupied(p) == deep);
        REQUIRE(loaded.IsOccupied(p) == deep);
        ++(deep ? inside : outside);
      }
    }
  }
  CHECK(inside > 2000);
  CHECK(outside > 20000);
  // Far outside OctoMap's key range, or not a number: free, not an error.
  CHECK_FALSE(built.IsOccupied(Eigen::Vector3d(1e9, 0, 0)));
  CHECK_FALSE(built.IsOccupied(Eigen::Vector3d(NAN, 0.1, 0.1)));
}

TEST_CASE("a map round-trips through .bt and .ot to the same occupied cells") {
  const OccupancyMap map = OccupancyMap::FromBoxes(kRes, kBoxes);
  const fs::path dir = TestDir("round_trip");
  for (const char* ext : {".bt", ".ot"}) {
    CAPTURE(ext);
    const std::string path = (dir / (std::string("map") + ext)).string();
    map.Save(path);
    const OccupancyMap back = OccupancyMap::Load(path);
    CHECK(back.resolution() == kRes);
    CHECK(Cells(back) == Cells(map));
    const MapStats a = map.Stats(), b = back.Stats();
    CHECK(b.nodes == a.nodes);
    CHECK(b.leaves == a.leaves);
    CHECK(b.occupied_leaves == a.occupied_leaves);
    CHECK((b.min_W - a.min_W).norm() == 0);
    CHECK((b.max_W - a.max_W).norm() == 0);
  }
  // The two formats are what their names say.
  CHECK(ReadBytes(dir / "map.bt").rfind("# Octomap OcTree binary file\n", 0) == 0);
  CHECK(ReadBytes(dir / "map.ot").rfind("# Octomap OcTree file\n", 0) == 0);
  // A copy is independent of the original and equal to it.
  OccupancyMap copy = map;
  CHECK(Cells(copy) == Cells(map));
  copy = OccupancyMap::FromBoxes(0.1, {});
  CHECK(Cells(map).size() == 3160);
}

TEST_CASE("an empty map round-trips in both formats") {
  const OccupancyMap empty = OccupancyMap::FromBoxes(0.1, {});
  CHECK(empty.OccupiedLeaves().empty());
  CHECK(empty.Stats().nodes == 0);
  const fs::path dir = TestDir("empty");
  for (const char* name : {"empty.bt", "empty.ot"}) {
    CAPTURE(name);
    empty.Save((dir / name).string());
    const OccupancyMap back = OccupancyMap::Load((dir / name).string());
    CHECK(back.resolution() == doctest::Approx(0.1));
    CHECK(back.OccupiedLeaves().empty());
    CHECK_FALSE(back.IsOccupied(Eigen::Vector3d::Zero()));
  }
}

TEST_CASE("bad map files throw a MapError naming the file") {
  const fs::path dir = TestDir("bad_files");
  // Large enough that half the file is well inside the tree data.
  const OccupancyMap map = OccupancyMap::FromBoxes(kRes, kBoxes);
  const std::string bt = (dir / "good.bt").string(), ot = (dir / "good.ot").string();
  map.Save(bt);
  map.Save(ot);
  const std::string bt_bytes = ReadBytes(bt), ot_bytes = ReadBytes(ot);
  REQUIRE(bt_bytes.size() > 300);
  const std::size_t bt_data = bt_bytes.find("\ndata\n") + 6;
  const std::size_t ot_data = ot_bytes.find("\ndata\n") + 6;
  REQUIRE(bt_data < bt_bytes.size() / 2);

  SUBCASE("missing") {
    const std::string path = (dir / "missing.bt").string();
    const std::string message = LoadError(path);
    CheckNamesFile(message, path);
    CHECK(message.find("no such file") != std::string::npos);
  }
  SUBCASE("a directory") { CheckNamesFile(LoadError(dir.string()), dir.string()); }
  SUBCASE("truncated: half of a valid .bt") {
    const std::string path = (dir / "half.bt").string();
    WriteBytes(path, bt_bytes.substr(0, bt_bytes.size() / 2));
    const std::string message = LoadError(path);
    CheckNamesFile(message, path);
    CHECK(message.find("truncated") != std::string::npos);
  }
  SUBCASE("truncated: every length of a .bt and a .ot") {
    for (const auto& [name, bytes] :
         {std::pair{"cut.bt", bt_bytes}, std::pair{"cut.ot", ot_bytes}}) {
      const std::string path = (dir / name).string();
      for (std::size_t n = 0; n < bytes.size(); n += 1 + n / 16) {
        CAPTURE(n);
        WriteBytes(path, bytes.substr(0, n));
        CheckNamesFile(LoadError(path), path);
      }
    }
  }
  SUBCASE("truncated inside the header") {
    const std::string path = (dir / "header.bt").string();
    WriteBytes(path, bt_bytes.substr(0, bt_data - 8));
    const std::string message = LoadError(path);
    CheckNamesFile(message, path);
    CHECK(message.find("header") != std::string::npos);
  }
  SUBCASE("corrupt: random bytes") {
    std::mt19937_64 rng(11);
    std::string noise(4096, '\0');
    for (char& c : noise) c = static_cast<char>(rng() & 0xff);
    const std::string path = (dir / "noise.bt").string();
    WriteBytes(path, noise);
    const std::string message = LoadError(path);
    CheckNamesFile(message, path);
    CHECK(message.find("not an OctoMap file") != std::string::npos);
  }
  SUBCASE("corrupt: a valid header over random data") {
    for (const auto& [name, bytes, data] :
         {std::tuple{"data.bt", bt_bytes, bt_data}, std::tuple{"data.ot", ot_bytes, ot_data}}) {
      for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        std::mt19937_64 rng(seed);
        std::string corrupt = bytes;
        for (std::size_t i = data; i < corrupt.size(); ++i)
          corrupt[i] = static_cast<char>(rng() & 0xff);
        const std::string path = (dir / name).string();
        WriteBytes(path, corrupt);
        CAPTURE(seed);
        CheckNamesFile(LoadError(path), path);
      }
    }
  }
  SUBCASE("corrupt: bytes after the tree") {
    const std::string path = (dir / "long.bt").string();
    WriteBytes(path, bt_bytes + "xx");
    const std::string message = LoadError(path);
    CheckNamesFile(message, path);
    CHECK(message.find("after the end of the tree") != std::string::npos);
  }
  SUBCASE("a .ot of another tree type") {
    octomap::ColorOcTree color(0.1);
    color.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), true);
    octomap::OcTreeStamped stamped(0.1);
    stamped.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), true);
    const std::string color_path = (dir / "color.ot").string();
    const std::string stamped_path = (dir / "stamped.ot").string();
    REQUIRE(color.write(color_path));
    REQUIRE(stamped.write(stamped_path));
    std::string message = LoadError(color_path);
    CheckNamesFile(message, color_path);
    CHECK(message.find("ColorOcTree") != std::string::npos);
    message = LoadError(stamped_path);
    CheckNamesFile(message, stamped_path);
    CHECK(message.find("OcTreeStamped") != std::string::npos);
    // A .bt holds occupancy only, whatever the tree type, so a ColorOcTree's .bt is a map.
    const std::string color_bt = (dir / "color.bt").string();
    REQUIRE(color.writeBinary(color_bt));
    CHECK(OccupancyMap::Load(color_bt).IsOccupied(Eigen::Vector3d(0.05, 0.05, 0.05)));
  }
  SUBCASE("saving to a bad name or place") {
    std::string path = (dir / "map.xyz").string();
    try {
      map.Save(path);
      FAIL("saved");
    } catch (const MapError& e) {
      CheckNamesFile(e.what(), path);
    }
    path = (dir / "no_such_dir" / "map.bt").string();
    try {
      map.Save(path);
      FAIL("saved");
    } catch (const MapError& e) {
      CheckNamesFile(e.what(), path);
    }
  }
}

TEST_CASE("a map from bad boxes is rejected: resolution, inverted box, too many cells") {
  CHECK_THROWS_AS(OccupancyMap::FromBoxes(0.0, {}), std::invalid_argument);
  CHECK_THROWS_AS(
      OccupancyMap::FromBoxes(0.1, {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 1)}}),
      std::invalid_argument);
  CHECK_THROWS_AS(
      OccupancyMap::FromBoxes(0.01, {{Eigen::Vector3d::Zero(), Eigen::Vector3d(1000, 1, 1)}}),
      std::invalid_argument);
  CHECK_THROWS_AS(
      OccupancyMap::FromBoxes(0.001, {{Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(10.0)}}),
      std::invalid_argument);
}

TEST_CASE("a room map has its walls outside the floor and a hole where the window is") {
  RoomSpec room;
  room.window = WindowSpec{WindowSpec::Wall::kPlusX, 0.0, 0.8, 1.2, 0.8};
  MapDescription d;
  d.room = room;
  const OccupancyMap map = BuildMap(d);
  // Inside free; each wall 0.1 m thick just outside the 4 m floor, 2 m high.
  CHECK_FALSE(map.IsOccupied(Eigen::Vector3d(0, 0, 1)));
  CHECK_FALSE(map.IsOccupied(Eigen::Vector3d(1.99, 1.99, 1)));
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(2.05, 1.5, 1), Eigen::Vector3d(-2.05, 0, 1), Eigen::Vector3d(0, 2.05, 1),
        Eigen::Vector3d(0.3, -2.05, 1.99), Eigen::Vector3d(2.05, 2.05, 0.01)}) {
    CAPTURE(p.transpose());
    CHECK(map.IsOccupied(p));
  }
  CHECK_FALSE(map.IsOccupied(Eigen::Vector3d(2.11, 0, 1)));
  CHECK_FALSE(map.IsOccupied(Eigen::Vector3d(0, 0, 2.01)));
  // The window: y in [-0.6, 0.6], z in [0.8, 1.6] of the +x wall is open; its frame is not.
  CHECK_FALSE(map.IsOccupied(Eigen::Vector3d(2.05, 0, 1.2)));
  CHECK_FALSE(map.IsOccupied(Eigen::Vector3d(2.05, 0.59, 0.81)));
  CHECK(map.IsOccupied(Eigen::Vector3d(2.05, 0.61, 1.2)));
  CHECK(map.IsOccupied(Eigen::Vector3d(2.05, 0, 0.79)));
  CHECK(map.IsOccupied(Eigen::Vector3d(2.05, 0, 1.61)));
  CHECK(map.IsOccupied(Eigen::Vector3d(-2.05, 0, 1.2)));
  // The cells: four walls of 2 x 84 (or 80) columns of 40 cells, less the window's 2 x 24 x 16.
  CHECK(Cells(map).size() == (2 * 2 * 84 + 2 * 2 * 80) * 40 - 2 * 24 * 16);

  room.window->width_m = 5.0;
  d.room = room;
  CHECK_THROWS_WITH_AS(BuildMap(d), doctest::Contains("room.window"), std::invalid_argument);
}

TEST_CASE("the same seed gives the same forest map, on every platform") {
  ForestSpec forest;
  forest.count = 30;
  forest.seed = 7;
  const auto a = PlacePillars(forest), b = PlacePillars(forest);
  REQUIRE(a.size() == 30);
  CHECK(a == b);
  // Pinned: a change of generator or of the uniform mapping changes the shipped maps.
  CHECK(a[0].x() == doctest::Approx(1.4754347640865766).epsilon(1e-12));
  CHECK(a[0].y() == doctest::Approx(2.6059469767773362).epsilon(1e-12));
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK((a[i].array() >= -3 + forest.radius_m).all());
    CHECK((a[i].array() <= 3 - forest.radius_m).all());
    for (std::size_t j = 0; j < i; ++j) CHECK((a[i] - a[j]).norm() >= forest.min_spacing_m);
  }
  MapDescription d;
  d.forest = forest;
  const std::set<Cell> cells = Cells(BuildMap(d));
  CHECK(cells == Cells(BuildMap(d)));
  d.forest->seed = 8;
  CHECK(cells != Cells(BuildMap(d)));
  // Every pillar is there: its axis is occupied from the floor to its top, and free above.
  const OccupancyMap map = BuildMap(MapDescription{0.05, std::nullopt, forest, std::nullopt, {}});
  for (const auto& axis : a) {
    CHECK(map.IsOccupied(Eigen::Vector3d(axis.x(), axis.y(), 0.01)));
    CHECK(map.IsOccupied(Eigen::Vector3d(axis.x(), axis.y(), 2.49)));
    CHECK_FALSE(map.IsOccupied(Eigen::Vector3d(axis.x(), axis.y(), 2.51)));
  }
  // Too many pillars for the spacing: a clear error, not an endless loop.
  forest.count = 200;
  forest.min_spacing_m = 1.0;
  CHECK_THROWS_WITH_AS(PlacePillars(forest), doctest::Contains("could not place 200 pillars"),
                       std::invalid_argument);
}

TEST_CASE("a pillar in a map holds the cells whose centres lie inside its cylinder") {
  const double res = 0.05, radius = 0.13;
  const Eigen::Vector2d axis(0.31, -0.07);
  const OccupancyMap map = OccupancyMap::FromBoxes(res, PillarBoxes(axis, radius, 0.5, res));
  std::set<Cell> expected;
  for (long i = -20; i <= 20; ++i)
    for (long j = -20; j <= 20; ++j)
      for (long k = 0; k < 10; ++k) {
        const Eigen::Vector2d c = (Eigen::Vector2d(i, j).array() + 0.5) * res;
        if ((c - axis).norm() <= radius) expected.insert({i, j, k});
      }
  CHECK(expected.size() > 10 * 15);
  CHECK(Cells(map) == expected);
}

TEST_CASE("map build: an unknown key exits 2 naming the file, the line and the key") {
  const fs::path dir = TestDir("build_errors");
  const std::string out = (dir / "out.bt").string();
  struct Case {
    const char* name;
    const char* text;
    int line;
    const char* key;
  };
  const Case cases[] = {
      {"top", "resolution: 0.05\nforrest: {}\n", 2, "'forrest'"},
      {"forest", "resolution: 0.05\nforest:\n  count: 3\n  radiuss: 0.1\n", 4, "'forest.radiuss'"},
      {"window",
       "resolution: 0.05\nroom:\n  size: [4, 4]\n  wall_height: 2\n  window:\n    wall: +x\n"
       "    bottom: 1\n    width: 1\n    height: 0.5\n    colour: red\n",
       10, "'room.window.colour'"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.name);
    const std::string path = WriteText(dir / (std::string(c.name) + ".yaml"), c.text);
    const ToolResult r = Tool({"build", path, "-o", out});
    CAPTURE(r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(path + ":" + std::to_string(c.line) + ":") != std::string::npos);
    CHECK(r.err.find(c.key) != std::string::npos);
    CHECK(r.err.find("unknown key") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("map build: bad values and missing keys exit 2 naming the key") {
  const fs::path dir = TestDir("build_values");
  const std::string out = (dir / "out.bt").string();
  struct Case {
    const char* name;
    const char* text;
    const char* where;  // "" : no line expected
    const char* key;
  };
  const Case cases[] = {
      {"negative",
       "resolution: 0.05\nforest: {count: 3, radius: -0.1, height: 1, seed: 1,\n"
       "  area: {min: [0, 0], max: [1, 1]}}\n",
       ":2:", "forest.radius"},
      {"fraction",
       "resolution: 0.05\nforest: {count: 2.5, radius: 0.1, height: 1, seed: 1,\n"
       "  area: {min: [0, 0], max: [1, 1]}}\n",
       ":2:", "forest.count"},
      {"missing", "resolution: 0.05\nroom: {size: [4, 4]}\n", ":2:", "room.wall_height"},
      {"wall",
       "resolution: 0.05\nroom:\n  size: [4, 4]\n  wall_height: 2\n"
       "  window: {wall: up, bottom: 1, width: 1, height: 1}\n",
       ":5:", "room.window.wall"},
      {"seed",
       "resolution: 0.05\nrandom_boxes:\n  count: 2\n  size_min: [0.1, 0.1, 0.1]\n"
       "  size_max: [0.2, 0.2, 0.2]\n  area: {min: [0, 0, 0], max: [1, 1, 1]}\n"
       "  seed: -3\n",
       ":7:", "random_boxes.seed"},
      {"no_resolution", "room: {size: [4, 4], wall_height: 2}\n", ":1:", "resolution"},
      {"crowded",
       "resolution: 0.05\nforest: {count: 100, radius: 0.1, height: 1, seed: 1,\n"
       "  min_spacing: 1, area: {min: [0, 0], max: [2, 2]}}\n",
       "", "forest: could not place"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.name);
    const std::string path = WriteText(dir / (std::string(c.name) + ".yaml"), c.text);
    const ToolResult r = Tool({"build", path, "-o", out});
    CAPTURE(r.err);
    CHECK(r.status == 2);
    CHECK(r.err.rfind("cfswarm: " + path + std::string(c.where), 0) == 0);
    CHECK(r.err.find(c.key) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
  // Command-line mistakes.
  CHECK(Tool({}).status == 2);
  CHECK(Tool({"frobnicate"}).status == 2);
  CHECK(Tool({"build"}).status == 2);
  CHECK(Tool({"build", "x.yaml", "-o", "x.png"}).err.find("must end in .bt or .ot") !=
        std::string::npos);
  CHECK(Tool({"stats"}).status == 2);
  const ToolResult help = Tool({"--help"});
  CHECK(help.status == 0);
  CHECK(help.out.find("cfswarm map build") != std::string::npos);
  CHECK(Tool({"build", "--help"}).status == 0);
}

TEST_CASE("map build writes the map it describes, and map stats reads it back") {
  const fs::path dir = TestDir("build_stats");
  const std::string desc = WriteText(dir / "two.yaml", R"(
resolution: 0.05
boxes:
  - {min: [0, 0, 0], max: [0.8, 0.4, 0.4]}
  - {min: [-0.6, -0.6, 0], max: [-0.2, -0.2, 1.2]}
  - {min: [-0.33, 0.12, 0.51], max: [0.27, 0.61, 0.77]}
)");
  const std::string out = (dir / "two.ot").string();
  ToolResult r = Tool({"build", desc, "-o", out});
  CAPTURE(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("wrote " + out) != std::string::npos);
  const OccupancyMap map = OccupancyMap::Load(out);
  CHECK(Cells(map) == ExpectedCells(kRes, kBoxes));

  r = Tool({"stats", out});
  CAPTURE(r.out);
  CHECK(r.status == 0);
  CHECK(r.out.find("resolution        0.05 m") != std::string::npos);
  CHECK(r.out.find("occupied cells    3160 of 0.05 m") != std::string::npos);
  CHECK(r.out.find("bounds z          [0, 1.2] m") != std::string::npos);
  CHECK(r.out.find("(" + std::to_string(map.Stats().occupied_leaves) + " occupied") !=
        std::string::npos);

  // The default output is the description's name with .bt.
  REQUIRE(Tool({"build", desc}).status == 0);
  CHECK(Cells(OccupancyMap::Load((dir / "two.bt").string())) == Cells(map));

  // A bad map file is bad input (2), and the message names it.
  const std::string bad = (dir / "bad.bt").string();
  WriteBytes(bad, "# Octomap OcTree binary file\nid OcTree\nsize 9\nres 0.05\ndata\n\x03");
  r = Tool({"stats", bad});
  CHECK(r.status == 2);
  CHECK(r.err.rfind("cfswarm: " + bad + ": ", 0) == 0);
  // An unwritable output is a failure (1), not bad input.
  r = Tool({"build", desc, "-o", (dir / "no_such_dir" / "x.bt").string()});
  CHECK(r.status == 1);
}

TEST_CASE("the shipped map descriptions build small maps, equal to the committed .bt files") {
  for (const char* name : {"room_window", "forest", "boxes"}) {
    CAPTURE(name);
    const MapDescription d = LoadMapDescription(Shipped(std::string(name) + ".yaml"));
    CHECK(d.resolution_m == 0.05);
    const OccupancyMap map = BuildMap(d);
    const MapStats stats = map.Stats();
    CHECK(stats.occupied_leaves > 100);
    CHECK(stats.occupied_leaves < 10000);
    const std::string bt = Shipped(std::string(name) + ".bt");
    REQUIRE(fs::exists(bt));
    CHECK(fs::file_size(bt) < 100 * 1024);
    CHECK(Cells(OccupancyMap::Load(bt)) == Cells(map));
  }
}

TEST_CASE("cfswarm map through the binary: an unknown key exits 2, stats prints only the table") {
  const fs::path dir = TestDir("binary");
  const std::string desc = WriteText(dir / "typo.yaml", R"(
resolution: 0.05
room:
  size: [4, 4]
  wall_hieght: 2
)");
  const std::string out = (dir / "typo.bt").string();
  ToolResult r = Binary(dir, "map build " + Quote(desc) + " -o " + Quote(out));
  CAPTURE(r.err);
  CHECK(r.status == 2);
  CHECK(r.err.rfind("cfswarm: " + desc + ":4: key 'room.wall_hieght': unknown key", 0) == 0);
  CHECK_FALSE(fs::exists(out));

  r = Binary(dir, "map stats " + Quote(Shipped("forest.bt")));
  CAPTURE(r.err);
  CHECK(r.status == 0);
  CHECK(r.out.find("occupied leaves") != std::string::npos);
  // Debian's OctoMap prints debug lines from its readers and writers; none get through.
  CHECK(r.err.empty());
}

}  // namespace
}  // namespace cfswarm
