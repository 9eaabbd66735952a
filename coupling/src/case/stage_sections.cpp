#include "cfddem/case/stage_sections.hpp"

namespace cfddem {

StageSections& stage_sections() {
  static StageSections sections{"stage section"};
  return sections;
}

}  // namespace cfddem
