// The live frame format (io/view/frame.h) byte by byte, and the page data helpers.
#include "io/view/frame.h"

#include <doctest/doctest.h>

#include <cstring>

#include "io/scenario.h"
#include "io/view/page_data.h"

namespace cfswarm {
namespace {

Swarm ThreeDrones() {
  Scenario scenario =
      LoadScenario(std::string(CFSWARM_SOURCE_DIR) + "/tests/view/data/three_drones.yaml");
  return Swarm(std::move(scenario.swarm), 1);
}

template <typename T>
T At(const std::string& bytes, std::size_t offset) {
  T value;
  std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;
}

TEST_CASE("a frame holds the header and every vehicle's pose at the documented offsets") {
  Swarm swarm = ThreeDrones();
  for (int k = 0; k < 2500; ++k) swarm.Step();  // mid-climb: positions and attitudes vary
  std::string bytes;
  EncodeFrame(swarm, 7, 1.25, &bytes);
  REQUIRE(bytes.size() == 48 + 3 * 32);
  CHECK(bytes.substr(0, 4) == "CFSV");
  CHECK(At<std::uint16_t>(bytes, 4) == 1);
  CHECK(At<std::uint16_t>(bytes, 6) == 48);
  CHECK(At<std::uint32_t>(bytes, 8) == 3);
  CHECK(At<std::uint32_t>(bytes, 12) == 7);
  CHECK(At<std::uint64_t>(bytes, 16) == 2500);
  CHECK(At<double>(bytes, 24) == doctest::Approx(2.5));
  CHECK(At<double>(bytes, 32) == 1.25);
  CHECK(At<std::uint32_t>(bytes, 40) == swarm.contact_count());
  CHECK(At<std::uint32_t>(bytes, 44) == swarm.crash_count());
  for (int i = 0; i < 3; ++i) {
    const std::size_t r = 48 + 32 * static_cast<std::size_t>(i);
    const BodyState& s = swarm.state(i);
    CHECK(At<float>(bytes, r + 0) == static_cast<float>(s.p_W.x()));
    CHECK(At<float>(bytes, r + 4) == static_cast<float>(s.p_W.y()));
    CHECK(At<float>(bytes, r + 8) == static_cast<float>(s.p_W.z()));
    CHECK(At<float>(bytes, r + 12) == static_cast<float>(s.q_WB.w()));
    CHECK(At<float>(bytes, r + 24) == static_cast<float>(s.q_WB.z()));
    CHECK(At<std::uint8_t>(bytes, r + 28) == static_cast<std::uint8_t>(swarm.vehicle(i).status()));
    CHECK(At<std::uint8_t>(bytes, r + 29) == 0);
  }
  // cf2 turns to yaw 0.8: its attitude is not the identity, and it climbs.
  CHECK(std::abs(At<float>(bytes, 48 + 32 + 24)) > 0.05f);
  CHECK(At<float>(bytes, 48 + 32 + 8) > 0.3f);

  Frame frame;
  std::string error;
  REQUIRE(DecodeFrame(bytes, &frame, &error));
  CHECK(frame.sequence == 7);
  CHECK(frame.tick == 2500);
  REQUIRE(frame.vehicles.size() == 3);
  CHECK(frame.vehicles[2].p_W[2] == static_cast<float>(swarm.state(2).p_W.z()));
  CHECK_FALSE(DecodeFrame(bytes.substr(0, 60), &frame, &error));
  CHECK(error.find("does not hold 3 vehicles") != std::string::npos);
  CHECK_FALSE(DecodeFrame("XXXX" + bytes.substr(4), &frame, &error));
}

TEST_CASE("base64 and JSON strings are what the page decodes") {
  CHECK(Base64("Man", 3) == "TWFu");
  CHECK(Base64("Ma", 2) == "TWE=");
  CHECK(Base64("M", 1) == "TQ==");
  CHECK(Base64("", 0).empty());
  const unsigned char high[] = {0xff, 0xfe, 0x00, 0x80};
  CHECK(Base64(high, 4) == "//4AgA==");
  // A string cannot close the page's <script> element.
  CHECK(JsonString("a</script>\"\\\n") == "\"a\\u003c/script\\u003e\\\"\\\\\\u000a\"");
  CHECK(JsonNumber(0.1) == "0.1");
  CHECK(JsonNumber(std::nan("")) == "null");
}

TEST_CASE("the world's obstacles are in the page's JSON: primitives and OctoMap voxels") {
  const WorldSpec world =
      LoadWorld(std::string(CFSWARM_SOURCE_DIR) + "/tests/view/data/three_drones.yaml");
  const std::string json = WorldJson(world);
  CHECK(json.find("\"name\":\"crate\",\"kind\":\"box\",\"shapes\":1") != std::string::npos);
  CHECK(json.find("\"name\":\"pole\",\"kind\":\"cylinder\"") != std::string::npos);
  CHECK(json.find("\"bounds\":{\"min\":[-3,-3,-0.1],\"max\":[3,3,3]}") != std::string::npos);
  // One box of 10 float32: 40 bytes, 56 base64 characters.
  const std::size_t boxes = json.find("\"boxes\":\"") + 9;
  CHECK(json.find('"', boxes) - boxes == 56);

  const WorldSpec room = LoadWorld(std::string(CFSWARM_SOURCE_DIR) + "/worlds/room_window.yaml");
  REQUIRE(!room.obstacles.empty());
  REQUIRE(room.obstacles[0].voxels > 0);
  const std::string room_json = WorldJson(room);
  CHECK(room_json.find("\"kind\":\"octomap\"") != std::string::npos);
  const std::size_t voxels = room_json.find("\"voxels\":\"") + 10;
  // 8 float32 per voxel.
  CHECK(room_json.find('"', voxels) - voxels == (room.obstacles[0].shapes.size() * 32 + 2) / 3 * 4);
}

}  // namespace
}  // namespace cfswarm
