// What a world holds besides its vehicles. Obstacle maps come here (worlds issue).
#pragma once

#include <Eigen/Core>

#include "engine/bullet_world.h"

namespace cfswarm {

struct WorldSpec {
  WorldConfig physics;                                    // gravity, ground
  Eigen::Vector3d wind_W = Eigen::Vector3d::Zero();       // constant wind, m/s
};

}  // namespace cfswarm
