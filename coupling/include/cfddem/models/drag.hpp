// Fluid-particle drag laws, selected by name from the case (`fluid.drag`).
//
// Convention (the force split of the fluid equations, "model A"): a law returns the drag
// coefficient K [kg/s] of one particle, so that its drag is K (u_f - v), with u_f the
// interstitial fluid velocity at the particle. The fluid receives -K (u_f - v) and
// carries -n grad(p); the particle gets K (u_f - v) - V grad(p) in addition, so in a
// fixed bed the total fluid force on a particle is K (u_f - v) / n.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cfddem/models/registry.hpp"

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

// `fluid.drag`: a law's name, or {law: NAME, PARAMETER: number, ...}.
struct DragSpec {
  std::string law;
  std::map<std::string, double> parameters;  // as given; the resolved case holds every one used
};

// The drag laws by name; each registers itself in its own file under coupling/src/models/drag/ and
// reads its own parameters.
using DragLaws = Registry<DragLaw, ModelParameters&>;
DragLaws& drag_laws();
// Throws std::invalid_argument listing the valid names when the law is unknown, or its
// parameters when it has no such parameter. `used`: the parameters it took, with defaults.
std::unique_ptr<DragLaw> make_drag_law(const DragSpec& spec, std::map<std::string, double>* used = nullptr);
std::unique_ptr<DragLaw> make_drag_law(const std::string& law);
std::vector<std::string> drag_law_names();

}  // namespace cfddem
