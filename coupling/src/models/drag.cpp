#include "cfddem/models/drag.hpp"

namespace cfddem {

DragLaws& drag_laws() {
  static DragLaws laws{"drag law"};
  return laws;
}

std::vector<std::string> drag_law_names() { return drag_laws().names(); }

std::unique_ptr<DragLaw> make_drag_law(const DragSpec& spec, std::map<std::string, double>* used) {
  ModelParameters parameters(spec.parameters);
  auto law = drag_laws().make(spec.law, parameters);
  parameters.check_all_used(fmt::format("drag law {}", spec.law));
  if (used) *used = parameters.used();
  return law;
}

std::unique_ptr<DragLaw> make_drag_law(const std::string& law) { return make_drag_law(DragSpec{law, {}}); }

}  // namespace cfddem
