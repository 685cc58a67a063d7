// What every motor-rig law of paper 000 knows about the plant: the nominal model it designs with,
// the parameter box [α] × [β], the friction compensation and its uncertainty, and the reference.
// The reference vector of the feedforward is w = [φ_d, ω_d, dω_d/dt] (the flat output φ_d and its
// derivatives), the desired state x_d = [φ_d, ω_d], ẋ_d = [ω_d, dω_d/dt].
#pragma once

#include <Eigen/Dense>

#include "numerics/interval.hpp"
#include "plants/motor_rig.hpp"

namespace sliver::runtime {

struct MotorDesign {
  // Nominal model of the design: an imperfect prior identification (choice, docs/runtime.md): the
  // true rig has (α, β) = (−1, 50); the design uses values 20 % and 10 % off.
  double alpha_nominal = -0.8;
  double beta_nominal = 55.0;
  double alpha_lo = -1.5, alpha_hi = 4.5, beta_lo = 30.0, beta_hi = 90.0;
  double friction_compensation = 0.04;             // T_S,nom (N·m)
  double friction_lo = 0.0, friction_hi = 0.08;    // [T_S] for the disturbance enclosure (N·m)
  plants::DrivingCycle cycle;

  struct Reference {
    Eigen::Vector2d xd, xd_dot;
    Eigen::Vector3d w;
  };
  Reference reference(double t) const {
    const auto r = cycle.at(t);
    return {Eigen::Vector2d(r.angle, r.rate), Eigen::Vector2d(r.rate, r.acceleration),
            Eigen::Vector3d(r.angle, r.rate, r.acceleration)};
  }
  // Flatness-based feedforward for u = S·w − kᵀx̂: with the nominal model the tracking error obeys
  // ė = (A − B kᵀ) e. S = [k1, k2 − α_nom/β_nom, 1/β_nom].
  Eigen::Vector3d flat_feedforward(const Eigen::Vector2d& k) const {
    return Eigen::Vector3d(k(0), k(1) - alpha_nominal / beta_nominal, 1.0 / beta_nominal);
  }
};

}  // namespace sliver::runtime
