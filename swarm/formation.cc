#include "swarm/formation.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cfswarm {
namespace {

double CircleRadius(const FormationSpec& spec) {
  if (spec.radius_m > 0) return spec.radius_m;
  return spec.count == 1 ? 0.0 : spec.spacing_m / (2.0 * std::sin(M_PI / spec.count));
}

}  // namespace

std::vector<Eigen::Vector3d> MakeFormation(const FormationSpec& spec) {
  if (spec.count < 1) {
    throw std::invalid_argument("a formation needs a count of at least 1, got " +
                                std::to_string(spec.count));
  }
  const bool circle_by_radius = spec.type == FormationSpec::Type::kCircle && spec.radius_m > 0;
  if (!circle_by_radius && !(spec.spacing_m > 0) && spec.count > 1) {
    throw std::invalid_argument("a formation needs a positive spacing");
  }
  const double c = std::cos(spec.yaw_rad), s = std::sin(spec.yaw_rad);
  auto place = [&](double x, double y) {
    return Eigen::Vector3d(spec.origin_W.x() + c * x - s * y, spec.origin_W.y() + s * x + c * y,
                           spec.origin_W.z());
  };
  std::vector<Eigen::Vector3d> points;
  points.reserve(spec.count);
  switch (spec.type) {
    case FormationSpec::Type::kGrid: {
      const int columns =
          spec.columns > 0
              ? spec.columns
              : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(spec.count))));
      for (int i = 0; i < spec.count; ++i) {
        points.push_back(place((i % columns) * spec.spacing_m, (i / columns) * spec.spacing_m));
      }
      break;
    }
    case FormationSpec::Type::kLine:
      for (int i = 0; i < spec.count; ++i) points.push_back(place(i * spec.spacing_m, 0.0));
      break;
    case FormationSpec::Type::kCircle: {
      const double r = CircleRadius(spec);
      for (int i = 0; i < spec.count; ++i) {
        const double a = 2.0 * M_PI * i / spec.count;
        points.push_back(place(r * std::cos(a), r * std::sin(a)));
      }
      break;
    }
  }
  return points;
}

double MinSpacing(const FormationSpec& spec) {
  if (spec.count < 2) return INFINITY;
  if (spec.type == FormationSpec::Type::kCircle) {
    return 2.0 * CircleRadius(spec) * std::sin(M_PI / spec.count);
  }
  return spec.spacing_m;
}

}  // namespace cfswarm
