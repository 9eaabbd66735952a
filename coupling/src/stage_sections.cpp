#include "cfddem/stage_sections.hpp"

#include <stdexcept>

namespace cfddem {

std::map<std::string, StageSection>& stage_sections() {
  static std::map<std::string, StageSection> sections;
  return sections;
}

StageSectionRegistration::StageSectionRegistration(const std::string& key, StageSection section) {
  if (!stage_sections().emplace(key, std::move(section)).second)
    throw std::logic_error(fmt::format("stage section '{}' registered twice", key));
}

}  // namespace cfddem
