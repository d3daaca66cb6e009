// Vehicles: a set of rigid DOFs (vertical displacements, m, positive downward; rotations, rad)
// with constant linear matrices, constant external loads, and contact points that move along the
// rail at the vehicle's speed. The engine integrates them with the rail's integrator and couples
// them through the contact law; several wheelsets or a sprung vehicle are further Vehicle types,
// not engine changes.
#pragma once

#include <Eigen/Dense>

#include <string>
#include <vector>

namespace trackdyn::vehicle {

struct ContactPoint {
  std::size_t dof = 0;          ///< vehicle DOF that carries this wheel (its displacement, m)
  double start_position = 0.0;  ///< x of the wheel at t = 0, m
  std::string name;             ///< e.g. "wheelset_0"
};

class Vehicle {
 public:
  virtual ~Vehicle() = default;
  [[nodiscard]] virtual std::size_t dofs() const = 0;
  [[nodiscard]] virtual Eigen::MatrixXd mass() const = 0;            ///< kg (kg m^2 for rotations)
  [[nodiscard]] virtual Eigen::MatrixXd damping() const = 0;         ///< N s/m
  [[nodiscard]] virtual Eigen::MatrixXd stiffness() const = 0;       ///< N/m
  [[nodiscard]] virtual Eigen::VectorXd external_force() const = 0;  ///< N, downward positive
  [[nodiscard]] virtual std::vector<ContactPoint> contact_points() const = 0;
  [[nodiscard]] virtual double speed() const = 0;  ///< m/s, constant, along +x
  /// z(0), m / rad: the suspension in static equilibrium under the loads with the wheel DOFs at 0
  /// (the contact then takes the load from t = 0). Default: all zero.
  [[nodiscard]] virtual Eigen::VectorXd initial_displacement() const {
    return Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dofs()));
  }
  /// Names of the DOFs for output, e.g. "wheelset_0", "body_pitch". Default: "z0", "z1", ...
  [[nodiscard]] virtual std::vector<std::string> dof_names() const {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < dofs(); ++i) names.push_back("z" + std::to_string(i));
    return names;
  }
};

/// One (half-)wheelset: a rigid mass carrying a constant static load.
///   m z'' = Q - F_contact
class Wheelset final : public Vehicle {
 public:
  Wheelset(double mass, double static_load, double speed, double start_position)
      : mass_(mass), load_(static_load), speed_(speed), start_(start_position) {}
  [[nodiscard]] std::size_t dofs() const override { return 1; }
  [[nodiscard]] Eigen::MatrixXd mass() const override { return Eigen::MatrixXd::Constant(1, 1, mass_); }
  [[nodiscard]] Eigen::MatrixXd damping() const override { return Eigen::MatrixXd::Zero(1, 1); }
  [[nodiscard]] Eigen::MatrixXd stiffness() const override { return Eigen::MatrixXd::Zero(1, 1); }
  [[nodiscard]] Eigen::VectorXd external_force() const override {
    return Eigen::VectorXd::Constant(1, load_);
  }
  [[nodiscard]] std::vector<ContactPoint> contact_points() const override {
    return {ContactPoint{0, start_, "wheelset_0"}};
  }
  [[nodiscard]] double speed() const override { return speed_; }

 private:
  double mass_, load_, speed_, start_;
};

/// No vehicle: no DOFs, no contact points (a run of point forces only, or a free vibration).
class NoVehicle final : public Vehicle {
 public:
  explicit NoVehicle(double speed = 0.0) : speed_(speed) {}
  [[nodiscard]] std::size_t dofs() const override { return 0; }
  [[nodiscard]] Eigen::MatrixXd mass() const override { return Eigen::MatrixXd(0, 0); }
  [[nodiscard]] Eigen::MatrixXd damping() const override { return Eigen::MatrixXd(0, 0); }
  [[nodiscard]] Eigen::MatrixXd stiffness() const override { return Eigen::MatrixXd(0, 0); }
  [[nodiscard]] Eigen::VectorXd external_force() const override { return Eigen::VectorXd(0); }
  [[nodiscard]] std::vector<ContactPoint> contact_points() const override { return {}; }
  [[nodiscard]] double speed() const override { return speed_; }

 private:
  double speed_;
};

}  // namespace trackdyn::vehicle
