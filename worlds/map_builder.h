// Obstacle maps from a short description: a room with walls and a window, a forest of vertical
// pillars, a random field of boxes and explicit boxes, rasterised into one OccupancyMap. Plain
// data here; io/map_tool.cc reads the description from YAML.
//
// World frame W: z up, the floor (ground) at z = 0; everything stands on it except boxes.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "worlds/occupancy_map.h"

namespace cfswarm {

// A rectangular hole through one wall of a room. With bottom_m = 0 it is a door.
struct WindowSpec {
  enum class Wall { kPlusX, kMinusX, kPlusY, kMinusY };  // the wall at +x, -x, +y or -y
  Wall wall = Wall::kPlusX;
  // Centre of the hole along the wall from the wall's middle, m: along +y for the x walls, along
  // +x for the y walls.
  double offset_m = 0;
  double bottom_m = 0.8;  // lower edge above the floor, m
  double width_m = 1.0;   // m, along the wall
  double height_m = 0.8;  // m
};

// Four walls around a rectangular floor. The walls stand outside the floor, so the free inside
// is exactly size_m; they overlap at the corners.
struct RoomSpec {
  Eigen::Vector2d center_W = Eigen::Vector2d::Zero();  // centre of the floor, m
  Eigen::Vector2d size_m{4.0, 4.0};                    // inside floor, x and y, m
  double wall_height_m = 2.0;                          // m
  double wall_thickness_m = 0.1;                       // m
  std::optional<WindowSpec> window;
};

// Vertical cylinders from the floor up, their axes placed uniformly at random so that every
// pillar lies wholly inside the area and no two axes are closer than min_spacing_m.
struct ForestSpec {
  int count = 30;
  double radius_m = 0.1;                                 // m, at least the map resolution
  double height_m = 2.5;                                 // m
  Eigen::Vector2d area_min_W = Eigen::Vector2d(-3, -3);  // m
  Eigen::Vector2d area_max_W = Eigen::Vector2d(3, 3);    // m
  double min_spacing_m = 0.8;                            // between axes, m
  std::uint64_t seed = 1;
};

// Axis-aligned boxes with edges drawn uniformly in [size_min_m, size_max_m] per axis, placed
// uniformly so that each lies wholly inside the area. They may overlap.
struct RandomBoxesSpec {
  int count = 10;
  Eigen::Vector3d size_min_m = Eigen::Vector3d::Constant(0.2);  // m, at least the resolution
  Eigen::Vector3d size_max_m = Eigen::Vector3d::Constant(0.6);  // m
  Eigen::Vector3d area_min_W = Eigen::Vector3d(-3, -3, 0);      // m
  Eigen::Vector3d area_max_W = Eigen::Vector3d(3, 3, 2);        // m
  bool on_ground = false;  // every box's bottom at area_min_W.z() instead of a random height
  std::uint64_t seed = 1;
};

struct MapDescription {
  double resolution_m = 0.05;  // edge of the smallest cell, m
  std::optional<RoomSpec> room;
  std::optional<ForestSpec> forest;
  std::optional<RandomBoxesSpec> random_boxes;
  std::vector<MapBox> boxes;  // explicit boxes, min and max corners, m, world frame
};

// The pieces of a room as boxes: each wall one box, the wall with the window four (below, above
// and either side of the hole).
std::vector<MapBox> RoomBoxes(const RoomSpec& room);

// The pillars' axes (x, y), m. The same spec and seed give the same axes on every platform: the
// generator is std::mt19937_64 and uniform numbers are made from its bits here, not by
// std::uniform_real_distribution (whose algorithm the standard leaves to the library).
std::vector<Eigen::Vector2d> PlacePillars(const ForestSpec& forest);

std::vector<MapBox> RandomBoxes(const RandomBoxesSpec& field);

// A pillar as one thin box per column of cells: the cells whose centres lie inside the cylinder.
std::vector<MapBox> PillarBoxes(const Eigen::Vector2d& axis_W, double radius_m, double height_m,
                                double resolution_m);

// Rasterises everything. Throws std::invalid_argument naming the part ("room.window: ...",
// "forest: ...") for a description that cannot be built.
OccupancyMap BuildMap(const MapDescription& description);

}  // namespace cfswarm
