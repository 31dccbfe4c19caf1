#include "io/view/frame.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>

namespace cfswarm {
namespace {

// The format is little-endian; so is every machine cfswarm is built for (x86-64, arm64), which
// lets fields be copied as they are.
static_assert(std::endian::native == std::endian::little, "frame.cc assumes a little-endian host");

template <typename T>
void Put(char* at, T value) {
  std::memcpy(at, &value, sizeof(T));
}

template <typename T>
T Get(const char* at) {
  T value;
  std::memcpy(&value, at, sizeof(T));
  return value;
}

std::uint32_t Saturate(std::int64_t count) {
  return static_cast<std::uint32_t>(
      std::clamp<std::int64_t>(count, 0, std::numeric_limits<std::uint32_t>::max()));
}

}  // namespace

void EncodeFrame(const Swarm& swarm, std::uint32_t sequence, double real_time_factor,
                 std::string* out) {
  const auto n = static_cast<std::size_t>(swarm.size());
  out->assign(kFrameHeaderBytes + kFrameRecordBytes * n, '\0');
  char* b = out->data();
  std::memcpy(b, "CFSV", 4);
  Put<std::uint16_t>(b + 4, kFrameVersion);
  Put<std::uint16_t>(b + 6, static_cast<std::uint16_t>(kFrameHeaderBytes));
  Put<std::uint32_t>(b + 8, static_cast<std::uint32_t>(n));
  Put<std::uint32_t>(b + 12, sequence);
  Put<std::uint64_t>(b + 16, static_cast<std::uint64_t>(swarm.clock().tick));
  Put<double>(b + 24, swarm.clock().seconds());
  Put<double>(b + 32, real_time_factor);
  Put<std::uint32_t>(b + 40, Saturate(swarm.contact_count()));
  Put<std::uint32_t>(b + 44, Saturate(swarm.crash_count()));
  for (std::size_t i = 0; i < n; ++i) {
    char* r = b + kFrameHeaderBytes + kFrameRecordBytes * i;
    const BodyState& s = swarm.state(static_cast<int>(i));
    const double values[7] = {s.p_W.x(),  s.p_W.y(),  s.p_W.z(), s.q_WB.w(),
                              s.q_WB.x(), s.q_WB.y(), s.q_WB.z()};
    for (int k = 0; k < 7; ++k) Put<float>(r + 4 * k, static_cast<float>(values[k]));
    r[28] = static_cast<char>(swarm.vehicle(static_cast<int>(i)).status());
  }
}

bool DecodeFrame(std::string_view bytes, Frame* frame, std::string* error) {
  if (bytes.size() < kFrameHeaderBytes || bytes.substr(0, 4) != "CFSV") {
    *error = "not a cfswarm frame (no CFSV magic)";
    return false;
  }
  const char* b = bytes.data();
  const auto version = Get<std::uint16_t>(b + 4);
  const auto header = Get<std::uint16_t>(b + 6);
  const auto n = Get<std::uint32_t>(b + 8);
  if (version != kFrameVersion) {
    *error = "frame version " + std::to_string(version);
    return false;
  }
  if (header < kFrameHeaderBytes || bytes.size() != header + kFrameRecordBytes * n) {
    *error = "frame of " + std::to_string(bytes.size()) + " bytes does not hold " +
             std::to_string(n) + " vehicles";
    return false;
  }
  frame->sequence = Get<std::uint32_t>(b + 12);
  frame->tick = Get<std::uint64_t>(b + 16);
  frame->t_s = Get<double>(b + 24);
  frame->real_time_factor = Get<double>(b + 32);
  frame->contacts = Get<std::uint32_t>(b + 40);
  frame->crashes = Get<std::uint32_t>(b + 44);
  frame->vehicles.assign(n, FramePose{});
  for (std::uint32_t i = 0; i < n; ++i) {
    const char* r = b + header + kFrameRecordBytes * i;
    FramePose& pose = frame->vehicles[i];
    for (int k = 0; k < 3; ++k) pose.p_W[k] = Get<float>(r + 4 * k);
    for (int k = 0; k < 4; ++k) pose.q_WB[k] = Get<float>(r + 12 + 4 * k);
    pose.status = static_cast<std::uint8_t>(r[28]);
  }
  return true;
}

}  // namespace cfswarm
