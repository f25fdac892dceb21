#pragma once
// Resultant force and torque on a body: what the fluid (ib), a solid model (solid) and the
// coupling exchange.
#include <Eigen/Core>

namespace hibmpm {

struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // about a point the producer names
};

}  // namespace hibmpm
