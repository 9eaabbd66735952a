// What a stage's `servo` section holds, for the actions and rules that look at the servo's
// walls or its target (its own file, servo.cpp, moves the walls).
#pragma once

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "cfddem/case/case.hpp"

namespace cfddem {

// Walls held at a target stress by the coupler's servo during a stage.
struct ServoSpec {
  std::string controller;    // servo controller name
  std::vector<Face> walls;   // the servo walls (the others keep their velocity)
  double target_stress;      // [Pa], compression positive; NaN: the branch's value (`confining`)
  double max_wall_speed;     // [m/s]
  double gain;               // fraction of the stress error closed per interval
  std::map<std::string, double> controller_parameters;  // the controller's own, defaults included
};

// The stage's servo, or nullptr where it has none.
inline const ServoSpec* servo_of(const StageSpec& s) { return s.section<ServoSpec>("servo"); }

// The stress a stage's servo holds: its own target, or in a branch the branch's value.
inline double servo_target(const StageSpec& s) {
  const ServoSpec& servo = *servo_of(s);
  return std::isnan(servo.target_stress) ? s.branch_value.value_or(NAN) : servo.target_stress;
}

// Whether the servo holds the face.
inline bool holds_wall(const ServoSpec& servo, Face f) {
  return std::find(servo.walls.begin(), servo.walls.end(), f) != servo.walls.end();
}

}  // namespace cfddem
