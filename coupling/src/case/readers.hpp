// The case reader's parts, one file per concept of the case (dem.cpp, fluid.cpp,
// stage.cpp, named_model.cpp), joined by case.cpp's load_case. Private to coupling/.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cfddem/case/case.hpp"
#include "cfddem/case/case_reader.hpp"

namespace cfddem {

DemSpec read_dem(CaseReader r);

FluidSpec read_fluid(CaseReader r, const DemSpec& dem);
void read_boundaries(CaseReader r, Boundaries& b);
void check_fluid_boundaries(const Boundaries& b, const std::string& file, const std::string& where);
// The fluid solvers that decompose their mesh over several ranks.
std::vector<std::string> decomposing_solvers();

// The engine's own keys of a stage; a `skipped` one is checked for its keys, not for what
// only a stage that runs needs (its confining pressures).
StageSpec read_stage(CaseReader& r, const DemSpec& dem, const std::optional<FluidSpec>& fluid, int case_interval,
                     const std::vector<double>& confining_pressures, bool skipped);
// Every stage key the engine did not read belongs to a stage action, which reads it.
void read_action_sections(CaseReader& r, const Case& c, StageSpec& s, ActionSections mode);
void check_stage_order(const Case& c, const CaseReader& top);

// A model chosen by name with parameters of its own (a drag law, a servo controller).
struct NamedModel {
  std::string name;
  std::map<std::string, double> parameters;
};
// Makes the model from its name and given parameters and gives every parameter it used;
// throws std::invalid_argument on one it does not have.
using ModelCheck = std::function<std::map<std::string, double>(const NamedModel&)>;
// `KEY: NAME`, or `KEY: {NAME_KEY: NAME, PARAMETER: number, ...}`; the resolved case holds
// every parameter the model used, defaults included.
NamedModel read_named_model(CaseReader& r, const std::string& key, const std::string& name_key,
                            const std::string& fallback, const std::vector<std::string>& names,
                            const ModelCheck& used_by);

}  // namespace cfddem
