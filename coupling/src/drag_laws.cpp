#include "cfddem/registry.hpp"
#include "drag/drag_laws.hpp"

namespace cfddem {

namespace {
// One line per drag law.
const Registry<DragLaw>& registry() {
  static const Registry<DragLaw> laws{"drag law", {
      {"di_felice", [] { return std::make_unique<DiFeliceDrag>(); }},
  }};
  return laws;
}
}  // namespace

std::vector<std::string> drag_law_names() { return registry().names(); }
std::unique_ptr<DragLaw> make_drag_law(const std::string& name) { return registry().make(name); }

}  // namespace cfddem
