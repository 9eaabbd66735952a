#include "readers.hpp"

#include <yaml-cpp/yaml.h>

#include <optional>

namespace cfddem {

NamedModel read_named_model(CaseReader& r, const std::string& key, const std::string& name_key,
                            const std::string& fallback, const std::vector<std::string>& names,
                            const ModelCheck& used_by) {
  NamedModel m;
  const bool bare = !r.has(key) || r.raw(key).IsScalar();
  std::optional<CaseReader> section;
  if (bare) {
    m.name = r.choice(key, fallback, names);
  } else {
    section.emplace(r.child(key));
    m.name = section->choice(name_key, fallback, names);
    m.parameters = section->numbers(name_key);
  }
  std::map<std::string, double> used;
  try {
    used = used_by(m);
  } catch (const std::invalid_argument& e) {
    r.fail(key, "the model's own parameters", e.what());
  }
  if (used.empty()) return m;
  if (!section) {
    r.raw(key) = YAML::Node(YAML::NodeType::Map);
    r.raw(key)[name_key] = m.name;
    section.emplace(r.child(key));
    section->choice(name_key, m.name, names);
  }
  section->set(used);
  m.parameters = used;
  return m;
}

}  // namespace cfddem
