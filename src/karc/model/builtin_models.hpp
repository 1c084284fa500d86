// The built-in robot models, one file per family (unicycles.cpp, integrators.cpp,
// quadrotor.cpp, car_trailer.cpp), made by name in models.cpp (makeModel).
#pragma once

#include "karc/model/model.hpp"

#include <limits>
#include <string>

namespace karc::builtin {

/// A state component without bounds.
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// First-order unicycle: x = [x, y, theta], u = [v, omega], |omega| <= wmax.
ModelPtr unicycle1(std::string name, double wmax, Footprint footprint);
/// Second-order unicycle: x = [x, y, theta, v, omega], u = [a, alpha].
ModelPtr unicycle2(std::string name, Footprint footprint);
/// Planar double integrator: x = [x, y, vx, vy], u = [ax, ay].
ModelPtr doubleIntegrator();
/// Planar single integrator (dynobench integrator1_2d): x = [x, y], u = [vx, vy].
ModelPtr integrator1();
/// 3D double integrator (dynobench integrator2_3d): x = [p (3), p' (3)], u = p''.
ModelPtr integrator2_3d();
/// The paper's second-order quadrotor: x = [p, angles, p', angular rates], u = [T, torques].
ModelPtr quadrotor();
/// dynobench's car with one trailer (car_first_order_with_1_trailers_0): x = [x, y, theta0, theta1].
ModelPtr carTrailer();

} // namespace karc::builtin
