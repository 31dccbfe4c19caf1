#include "vehicles/aero.h"

#include <cmath>

namespace cfswarm {

double Wake::ExpMinus(double x) { return std::exp(-x); }

}  // namespace cfswarm
