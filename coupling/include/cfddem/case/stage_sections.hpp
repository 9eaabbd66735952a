// A stage's own sections beyond the engine's keys (`until`, `loading`, ...): each belongs
// to a stage action of the coupler, which registers from its own file how the section is
// read and what `cfddem check` says about it. The case reader hands every stage key it
// does not read itself to these; a key nobody registered is an error listing the valid
// ones.
#pragma once

#include <any>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "cfddem/case/case.hpp"
#include "cfddem/case/case_reader.hpp"
#include "cfddem/models/registry.hpp"
#include "cfddem/case/stability.hpp"

namespace cfddem {

struct StageSection {
  // Validates the section, writing its defaults into it, against the case read so far
  // and the stage's engine keys; gives its value for StageSpec::sections.
  std::function<std::any(CaseReader& section, const Case& c, const StageSpec& stage)> read;
  // What `cfddem check` says of the stage because of the section (may be unset).
  std::function<std::vector<Finding>(const Case& c, const StageSpec& stage)> findings;
};

using StageSections = Table<StageSection>;
StageSections& stage_sections();

}  // namespace cfddem
