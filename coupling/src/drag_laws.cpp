#include "cfddem/drag.hpp"

namespace cfddem {

DragLaws& drag_laws() {
  static DragLaws laws{"drag law"};
  return laws;
}

std::vector<std::string> drag_law_names() { return drag_laws().names(); }
std::unique_ptr<DragLaw> make_drag_law(const std::string& name) { return drag_laws().make(name); }

}  // namespace cfddem
