// The case reader's parts, one file per concept of the case (dem.cpp, fluid.cpp,
// stage.cpp, named_model.cpp), joined by case.cpp's load_case. Private to coupling/.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "cfddem/case/case.hpp"
#include "cfddem/case/case_reader.hpp"

namespace cfddem {

DemSpec read_dem(CaseReader r);
// A coefficient per pair of particle groups under `key`: one number for every pair, or a
// map naming each pair once as "a-b" ({coarse-coarse: 0.5, coarse-fine: 0.3, fine-fine:
// 0.1}); `fallback` where the key is absent. The resolved case holds the map.
PairCoefficients read_pair_coefficients(CaseReader& r, const std::string& key, const PairCoefficients& fallback,
                                        const std::vector<ParticleGroup>& groups);

FluidSpec read_fluid(CaseReader r, const DemSpec& dem);
void read_boundaries(CaseReader r, Boundaries& b);
void check_fluid_boundaries(const Boundaries& b, const std::string& file, const std::string& where);
// The fluid solvers that decompose their mesh over several ranks.
std::vector<std::string> decomposing_solvers();

// The engine's own keys of a stage. `branch_values`: the case's planned list, whose
// largest value stands for every branch where the stage needs one number (a stiffness
// number's modulus and step).
StageSpec read_stage(CaseReader& r, const DemSpec& dem, const std::optional<FluidSpec>& fluid, int case_interval,
                     const std::vector<double>& branch_values);
// Every stage key the engine did not read belongs to a stage action, which reads it;
// a section that says so makes its stage run once per branch (StageSpec::per_branch).
void read_action_sections(CaseReader& r, const Case& c, StageSpec& s, ActionSections mode);
void check_stage_order(const Case& c, const CaseReader& top);
// A stiffness number in a stage that does not branch (`dem`: the stage's dem section).
[[noreturn]] void fail_stiffness_without_branches(const CaseReader& dem);

}  // namespace cfddem
