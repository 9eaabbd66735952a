// Fluid-particle drag laws, selected by name from the case (`fluid.drag`).
//
// Convention (the force split of the fluid equations, "model A"): a law returns the drag
// coefficient K [kg/s] of one particle, so that its drag is K (u_f - v), with u_f the
// interstitial fluid velocity at the particle. The fluid receives -K (u_f - v) and
// carries -n grad(p); the particle gets K (u_f - v) - V grad(p) in addition, so in a
// fixed bed the total fluid force on a particle is K (u_f - v) / n.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "cfddem/registry.hpp"

namespace cfddem {

struct DragQuery {
  double diameter;       // [m]
  double porosity;       // local fluid fraction n [-]
  double slip_speed;     // |u_f - v| with u_f interstitial [m/s]
  double fluid_density;  // [kg/m3]
  double viscosity;      // dynamic [Pa s]
};

class DragLaw {
 public:
  virtual ~DragLaw() = default;
  virtual double coefficient(const DragQuery& q) const = 0;
};

// The drag laws by name; each registers itself in its own file under src/drag/.
using DragLaws = Registry<DragLaw>;
DragLaws& drag_laws();
// Throws std::invalid_argument listing the valid names when `name` is unknown.
std::unique_ptr<DragLaw> make_drag_law(const std::string& name);
std::vector<std::string> drag_law_names();

}  // namespace cfddem
