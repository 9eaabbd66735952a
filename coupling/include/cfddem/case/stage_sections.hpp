// A stage's own sections beyond the engine's keys (`servo`, `until`, `loading`, ...): each
// belongs to a stage action of the coupler or of an application, which registers from its own file how the section is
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
  // The fluid's faces the section makes pressure faces in its stage (may be unset): the
  // case reader applies them before it checks the stage's boundaries; the fluid process,
  // which reads no sections, takes them from begin_stage's pressures.
  std::function<void(const std::any& value, Boundaries& boundaries)> fluid_faces;
  // The fastest fluid speed [m/s] the section may drive, for the Courant estimate (may be unset).
  std::function<double(const Case& c, const std::any& value)> fluid_speed;
  // Whether the section's value makes its stage run once per value of the case's planned
  // list (may be unset: it does not).
  std::function<bool(const std::any& value)> per_branch;
  // Sections read before this one where the stage has them, so that its reader finds
  // their values in the stage (a rule that watches the servo's walls).
  std::vector<std::string> after;
};

using StageSections = Table<StageSection>;
StageSections& stage_sections();

}  // namespace cfddem
