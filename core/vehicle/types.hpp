// The vehicle models a scenario can choose ([vehicle] type); model::make_vehicle builds them.
#pragma once

namespace trackdyn::vehicle {

enum class VehicleType {
  wheelset,      ///< one half wheelset with a constant load (the seed's; vehicle/vehicle.hpp)
  wheelsets,     ///< several independent half wheelsets at spacings (vehicle/wheelsets.hpp)
  half_car,      ///< 10-DOF vertical half car (vehicle/half_car.hpp)
  sprung_mass,   ///< Biggs' sprung mass on a light wheel (vehicle/sprung_mass.hpp)
  moving_force,  ///< massless point forces (vehicle/force_signal.hpp), moving or standing
  none           ///< no vehicle (a free vibration from given initial fields)
};

}  // namespace trackdyn::vehicle
