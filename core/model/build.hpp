// Model builder: a validated Scenario -> the engine's SimulationSetup (mesh, rail, foundation,
// vehicle, contact, integrator options). Pure function; no I/O.
#pragma once

#include "engine/simulation.hpp"
#include "scenario/scenario.hpp"

namespace trackdyn::model {

[[nodiscard]] engine::SimulationSetup build_setup(const scenario::Scenario& s);

}  // namespace trackdyn::model
