// Formation generators: the spawn points of a group of vehicles.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace cfswarm {

struct FormationSpec {
  enum class Type { kGrid, kLine, kCircle };
  Type type = Type::kGrid;
  int count = 0;
  int columns = 0;       // grid: vehicles per row (0: the smallest square that holds count)
  double spacing_m = 0;  // grid, line: distance between neighbours; circle: chord (if no radius)
  double radius_m = 0;   // circle: radius (0: from spacing)
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();  // first vehicle (grid, line) or centre
  double yaw_rad = 0;  // rotation of the formation about z (the line's direction)
};

// Throws std::invalid_argument for a count below 1 or a non-positive size.
std::vector<Eigen::Vector3d> MakeFormation(const FormationSpec& spec);
// The smallest distance between two vehicles of the formation.
double MinSpacing(const FormationSpec& spec);

}  // namespace cfswarm
