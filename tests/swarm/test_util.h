// Helpers shared by the swarm tests.
#pragma once

#include <string>

#include "io/scenario.h"

namespace cfswarm::test {

inline std::string ScenarioPath(const std::string& name) {
  return std::string(CFSWARM_SOURCE_DIR) + "/scenarios/" + name;
}

inline Scenario Load(const std::string& name) { return LoadScenario(ScenarioPath(name)); }

}  // namespace cfswarm::test
