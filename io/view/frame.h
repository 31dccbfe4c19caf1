// The live view's binary frame: the poses of every vehicle at one tick, as one WebSocket binary
// message. Little-endian throughout; 48 header bytes, then 32 bytes per vehicle in the swarm's
// index order (the order of the ids in the hello message):
//
//   offset  bytes  type     field
//        0      4  char[4]  magic "CFSV"
//        4      2  u16      format version, 1
//        6      2  u16      header size in bytes, 48 (records start here)
//        8      4  u32      vehicle count N
//       12      4  u32      frame sequence number: 0, 1, 2, ... for every frame the simulation
//                           made; a gap seen by a client is the frames dropped for it
//       16      8  u64      tick
//       24      8  f64      simulated time, s (tick / physics rate)
//       32      8  f64      real-time factor: simulated s per wall s over the last second or so
//       40      4  u32      contacts so far (saturates at 2^32 - 1)
//       44      4  u32      crashes so far
//   48 + 32 i, vehicle i:
//        0     12  f32 x 3  position of the CoG, m, world frame (x, y, z)
//       12     16  f32 x 4  attitude q_WB (w, x, y, z)
//       28      1  u8       status: 0 ok, 1 crashed, 2 out_of_bounds, 3 non_finite
//       29      3  u8 x 3   zero
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "swarm/swarm.h"

namespace cfswarm {

inline constexpr std::size_t kFrameHeaderBytes = 48;
inline constexpr std::size_t kFrameRecordBytes = 32;
inline constexpr std::uint16_t kFrameVersion = 1;

// Writes the swarm's current tick into *out (resized to 48 + 32 N bytes).
void EncodeFrame(const Swarm& swarm, std::uint32_t sequence, double real_time_factor,
                 std::string* out);

struct FramePose {
  float p_W[3] = {0, 0, 0};
  float q_WB[4] = {1, 0, 0, 0};  // w, x, y, z
  std::uint8_t status = 0;
};

struct Frame {
  std::uint32_t sequence = 0;
  std::uint64_t tick = 0;
  double t_s = 0;
  double real_time_factor = 0;
  std::uint32_t contacts = 0;
  std::uint32_t crashes = 0;
  std::vector<FramePose> vehicles;
};

// Reads a frame (tests and tools); false with a reason for anything that is not one.
bool DecodeFrame(std::string_view bytes, Frame* frame, std::string* error);

}  // namespace cfswarm
