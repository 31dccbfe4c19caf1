// `cfswarm view`: a state log (and optionally its contacts and world) as one self-contained HTML
// page that plays the run back in 3D (viewer/). The log is resampled to at most `rate_hz` frames
// per second, and thinned further when vehicles x frames would exceed `max_samples`.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace cfswarm {

struct ViewOptions {
  std::string log_path;       // the state log (cfswarm run --log)
  std::string world_path;     // a world file or a scenario file ("" : ground only)
  std::string contacts_path;  // cfswarm run --contacts ("" : none)
  std::string out_path = "view.html";
  double rate_hz = 30;  // frames per second of the page, at most
  // Vehicles x frames kept in the page: 21 bytes each (float32 position, int16 attitude, status),
  // 28 in base64, so about 112 MB of page at the cap.
  std::size_t max_samples = 4'000'000;
  bool quiet = false;
};

// The log as the page stores it: frames at `times`, every vehicle in every frame (a vehicle
// missing from a tick keeps its last pose).
struct ReplayLog {
  std::vector<std::string> ids;  // the order of the first tick's rows
  std::vector<double> times;     // s, increasing
  std::vector<float> p_W;        // [frame][vehicle][x, y, z], m
  std::vector<std::int16_t> q;   // [frame][vehicle][w, x, y, z] * 32767
  std::vector<std::uint8_t>
      status;              // [frame][vehicle]: 0 ok, 1 crashed, 2 out_of_bounds, 3 non_finite
  double log_rate_hz = 0;  // rows per vehicle per second in the file (from its first ticks)
  double rate_hz = 0;      // frames per second kept (log_rate_hz when it is not resampled)
  std::size_t rows = 0;    // data rows read
  bool capped = false;     // thinned below the requested rate to stay under max_samples
};

// Reads a state log. Throws InputError "file:line: message" for a missing file, a missing column,
// a malformed row, an unknown status or time running backwards.
ReplayLog ReadReplayLog(const std::string& path, double rate_hz, std::size_t max_samples);

struct ContactRow {
  double t_s = 0;
  std::string a, b;
  double impulse_Ns = 0;
  float p_W[3] = {0, 0, 0};
  bool crash = false;
};

// Reads a contacts CSV (t,a,b,impulse,x,y,z,crash). Throws InputError like ReadReplayLog.
std::vector<ContactRow> ReadContacts(const std::string& path);

// The page's data (viewer/src/data.js reads it); `world_json` from WorldJson, or "" for none.
std::string ReplayJson(const ReplayLog& log, const std::vector<ContactRow>& contacts,
                       const std::string& world_json, const std::string& title);

// The whole command; returns the exit status (0, or 2 for bad input with the message printed).
int RunView(const ViewOptions& options);

}  // namespace cfswarm
