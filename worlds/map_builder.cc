#include "worlds/map_builder.h"

#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

namespace cfswarm {
namespace {

std::string Num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

[[noreturn]] void Invalid(const std::string& part, const std::string& message) {
  throw std::invalid_argument(part + ": " + message);
}

void RequirePositive(const std::string& part, const char* name, double v) {
  if (!std::isfinite(v) || v <= 0) Invalid(part, std::string(name) + " must be > 0, got " + Num(v));
}

// Uniform in [0, 1) from the top 53 bits, the same on every standard library.
double Uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double Uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * Uniform(rng); }

MapBox Box(double x0, double y0, double z0, double x1, double y1, double z1) {
  return {Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1)};
}

}  // namespace

std::vector<MapBox> RoomBoxes(const RoomSpec& room) {
  RequirePositive("room", "size x", room.size_m.x());
  RequirePositive("room", "size y", room.size_m.y());
  RequirePositive("room", "wall_height", room.wall_height_m);
  RequirePositive("room", "wall_thickness", room.wall_thickness_m);
  if (!room.center_W.allFinite()) Invalid("room", "center must be finite");
  const double cx = room.center_W.x(), cy = room.center_W.y();
  const double hx = room.size_m.x() / 2, hy = room.size_m.y() / 2;
  const double t = room.wall_thickness_m, h = room.wall_height_m;

  // A wall as an interval across it [a0, a1], along it [b0, b1] and up [0, h], in the wall's own
  // axes (across = x for the x walls, y for the y walls).
  struct Wall {
    bool across_x;
    double a0, a1, b0, b1;
    WindowSpec::Wall id;
  };
  const Wall walls[4] = {
      {true, cx + hx, cx + hx + t, cy - hy - t, cy + hy + t, WindowSpec::Wall::kPlusX},
      {true, cx - hx - t, cx - hx, cy - hy - t, cy + hy + t, WindowSpec::Wall::kMinusX},
      {false, cy + hy, cy + hy + t, cx - hx, cx + hx, WindowSpec::Wall::kPlusY},
      {false, cy - hy - t, cy - hy, cx - hx, cx + hx, WindowSpec::Wall::kMinusY},
  };
  std::vector<MapBox> boxes;
  const auto add = [&](const Wall& w, double b0, double b1, double z0, double z1) {
    boxes.push_back(w.across_x ? Box(w.a0, b0, z0, w.a1, b1, z1) : Box(b0, w.a0, z0, b1, w.a1, z1));
  };
  for (const Wall& w : walls) {
    if (!room.window || room.window->wall != w.id) {
      add(w, w.b0, w.b1, 0, h);
      continue;
    }
    const WindowSpec& win = *room.window;
    RequirePositive("room.window", "width", win.width_m);
    RequirePositive("room.window", "height", win.height_m);
    // The hole lies within the inside length of its wall and within its height.
    const double middle = w.across_x ? cy : cx;
    const double half_inside = w.across_x ? hy : hx;
    const double lo = middle + win.offset_m - win.width_m / 2;
    const double hi = middle + win.offset_m + win.width_m / 2;
    const double top = win.bottom_m + win.height_m;
    if (!std::isfinite(win.offset_m) || lo < middle - half_inside || hi > middle + half_inside) {
      Invalid("room.window",
              "the window (offset " + Num(win.offset_m) + " m, width " + Num(win.width_m) +
                  " m) does not fit in the wall's inside length " + Num(2 * half_inside) + " m");
    }
    if (!(win.bottom_m >= 0) || top > h) {
      Invalid("room.window", "the window (bottom " + Num(win.bottom_m) + " m, height " +
                                 Num(win.height_m) + " m) does not fit in the wall height " +
                                 Num(h) + " m");
    }
    if (win.bottom_m > 0) add(w, w.b0, w.b1, 0, win.bottom_m);
    if (top < h) add(w, w.b0, w.b1, top, h);
    add(w, w.b0, lo, win.bottom_m, top);
    add(w, hi, w.b1, win.bottom_m, top);
  }
  return boxes;
}

std::vector<Eigen::Vector2d> PlacePillars(const ForestSpec& forest) {
  if (forest.count < 0) Invalid("forest", "count must be >= 0");
  RequirePositive("forest", "radius", forest.radius_m);
  RequirePositive("forest", "height", forest.height_m);
  if (!(forest.min_spacing_m >= 0) || !std::isfinite(forest.min_spacing_m))
    Invalid("forest", "min_spacing must be >= 0");
  if (!forest.area_min_W.allFinite() || !forest.area_max_W.allFinite())
    Invalid("forest", "area must be finite");
  // The axes are drawn where the whole pillar stays in the area.
  const Eigen::Vector2d lo = forest.area_min_W.array() + forest.radius_m;
  const Eigen::Vector2d hi = forest.area_max_W.array() - forest.radius_m;
  if (forest.count > 0 && (lo.array() > hi.array()).any())
    Invalid("forest", "the area is narrower than one pillar");

  std::mt19937_64 rng(forest.seed);
  std::vector<Eigen::Vector2d> axes;
  const long max_attempts = 1000L * forest.count + 1000;
  long attempts = 0;
  while (static_cast<int>(axes.size()) < forest.count) {
    if (++attempts > max_attempts) {
      Invalid("forest", "could not place " + std::to_string(forest.count) + " pillars " +
                            Num(forest.min_spacing_m) + " m apart in the area (placed " +
                            std::to_string(axes.size()) + " in " + std::to_string(max_attempts) +
                            " tries); lower count or min_spacing, or enlarge the area");
    }
    const double x = Uniform(rng, lo.x(), hi.x());
    const double y = Uniform(rng, lo.y(), hi.y());
    const Eigen::Vector2d p(x, y);
    bool clear = true;
    for (const auto& q : axes) clear = clear && (p - q).norm() >= forest.min_spacing_m;
    if (clear) axes.push_back(p);
  }
  return axes;
}

std::vector<MapBox> PillarBoxes(const Eigen::Vector2d& axis_W, double radius_m, double height_m,
                                double resolution_m) {
  std::vector<MapBox> boxes;
  const double r2 = radius_m * radius_m;
  const long i0 = static_cast<long>(std::floor((axis_W.x() - radius_m) / resolution_m)) - 1;
  const long i1 = static_cast<long>(std::floor((axis_W.x() + radius_m) / resolution_m)) + 1;
  for (long i = i0; i <= i1; ++i) {
    // Column centres as OctoMap computes them: (i + 0.5) * resolution.
    const double x = (static_cast<double>(i) + 0.5) * resolution_m;
    const double dx = x - axis_W.x();
    if (dx * dx > r2) continue;
    const double dy = std::sqrt(r2 - dx * dx);
    // A quarter cell either side of the centre catches that column and no other.
    boxes.push_back(Box(x - resolution_m / 4, axis_W.y() - dy, 0, x + resolution_m / 4,
                        axis_W.y() + dy, height_m));
  }
  return boxes;
}

std::vector<MapBox> RandomBoxes(const RandomBoxesSpec& field) {
  if (field.count < 0) Invalid("random_boxes", "count must be >= 0");
  for (int a = 0; a < 3; ++a) {
    RequirePositive("random_boxes", "size_min", field.size_min_m[a]);
    if (!(field.size_max_m[a] >= field.size_min_m[a]) || !std::isfinite(field.size_max_m[a]))
      Invalid("random_boxes", "size_max must be >= size_min on every axis");
    if (!std::isfinite(field.area_min_W[a]) || !std::isfinite(field.area_max_W[a]) ||
        field.area_max_W[a] - field.area_min_W[a] < field.size_max_m[a]) {
      Invalid("random_boxes",
              "the area is smaller than size_max on axis " + std::string(1, "xyz"[a]));
    }
  }
  std::mt19937_64 rng(field.seed);
  std::vector<MapBox> boxes;
  for (int k = 0; k < field.count; ++k) {
    Eigen::Vector3d size, lo;
    for (int a = 0; a < 3; ++a) size[a] = Uniform(rng, field.size_min_m[a], field.size_max_m[a]);
    // Always three draws for the corner, so on_ground does not move the boxes in x and y.
    for (int a = 0; a < 3; ++a)
      lo[a] = Uniform(rng, field.area_min_W[a], field.area_max_W[a] - size[a]);
    if (field.on_ground) lo.z() = field.area_min_W.z();
    boxes.push_back({lo, lo + size});
  }
  return boxes;
}

OccupancyMap BuildMap(const MapDescription& d) {
  const double res = d.resolution_m;
  if (!std::isfinite(res) || res <= 0) {
    throw std::invalid_argument("resolution must be > 0, got " + Num(res));
  }
  std::vector<MapBox> boxes;
  if (d.room) {
    for (const MapBox& b : RoomBoxes(*d.room)) boxes.push_back(b);
  }
  if (d.forest) {
    if (d.forest->radius_m < res) {
      Invalid("forest", "radius " + Num(d.forest->radius_m) + " m is below the resolution " +
                            Num(res) + " m, so a pillar could miss every cell");
    }
    for (const Eigen::Vector2d& axis : PlacePillars(*d.forest)) {
      for (const MapBox& b : PillarBoxes(axis, d.forest->radius_m, d.forest->height_m, res))
        boxes.push_back(b);
    }
  }
  if (d.random_boxes) {
    if ((d.random_boxes->size_min_m.array() < res).any()) {
      Invalid("random_boxes", "size_min is below the resolution " + Num(res) +
                                  " m, so a box could miss every cell");
    }
    for (const MapBox& b : RandomBoxes(*d.random_boxes)) boxes.push_back(b);
  }
  for (const MapBox& b : d.boxes) boxes.push_back(b);
  return OccupancyMap::FromBoxes(res, boxes);
}

}  // namespace cfswarm
