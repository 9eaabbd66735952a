#include <functional>
#include <map>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "drag/drag_laws.hpp"

namespace cfddem {

namespace {
// The registry: one line per drag law.
const std::map<std::string, std::function<std::unique_ptr<DragLaw>()>>& registry() {
  static const std::map<std::string, std::function<std::unique_ptr<DragLaw>()>> laws{
      {"di_felice", [] { return std::make_unique<DiFeliceDrag>(); }},
  };
  return laws;
}
}  // namespace

std::vector<std::string> drag_law_names() {
  std::vector<std::string> names;
  for (const auto& kv : registry()) names.push_back(kv.first);
  return names;
}

std::unique_ptr<DragLaw> make_drag_law(const std::string& name) {
  const auto it = registry().find(name);
  if (it == registry().end())
    throw std::invalid_argument(
        fmt::format("unknown drag law '{}' (valid: {})", name, fmt::join(drag_law_names(), ", ")));
  return it->second();
}

}  // namespace cfddem
