#include "start_from.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <H5Cpp.h>

#include <algorithm>
#include <fstream>
#include <vector>

#include "stage_plan.hpp"

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace cfddem {

namespace {

// The planned labels up to and including `stage`.
std::vector<std::string> labels_up_to(const Case& c, const std::string& stage) {
  std::vector<std::string> all;
  for (const auto& p : plan(c)) all.push_back(p.label);
  const auto it = std::find(all.begin(), all.end(), stage);
  if (it == all.end())
    throw CaseError(fmt::format("--stage {}: not a stage of the case's plan (its stages: {})", stage, fmt::join(all, ", ")));
  return {all.begin(), it + 1};
}

// The same grains in the same box: the restart holds them, the case must agree.
void check_same_specimen(const Case& c, const Case& source, const fs::path& folder) {
  auto groups = [](const Case& k) {
    std::vector<std::string> out;
    for (const auto& g : k.dem.particles)
      out.push_back(fmt::format("{} ({} of {:g} m)", g.name, g.count + g.positions.size(), g.diameter));
    return out;
  };
  if (groups(c) != groups(source))
    throw CaseError(fmt::format("--from {}: its particles are {}, the case's {}: not the same specimen", folder.string(),
                                fmt::join(groups(source), ", "), fmt::join(groups(c), ", ")));
  if (c.dem.domain.min != source.dem.domain.min || c.dem.domain.max != source.dem.domain.max)
    throw CaseError(fmt::format("--from {}: its dem.domain differs from the case's", folder.string()));
}

// results.h5 with only the stages in `labels` (later ones belong to the source's variant).
void copy_results(const fs::path& from, const fs::path& to, const std::vector<std::string>& labels) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  H5::H5File file(to.string(), H5F_ACC_RDWR);
  H5::Group stages = file.openGroup("/stages");
  std::vector<std::string> others;
  for (hsize_t i = 0; i < stages.getNumObjs(); ++i)
    if (std::find(labels.begin(), labels.end(), stages.getObjnameByIdx(i)) == labels.end())
      others.push_back(stages.getObjnameByIdx(i));
  for (const auto& name : others) stages.unlink(name);
}

}  // namespace

StartingPoint starting_point(const Case& c, const fs::path& source, const std::string& stage) {
  const RunFolder from = RunFolder::view(source);
  if (!fs::is_regular_file(from.summary()) || !fs::is_regular_file(from.resolved_case()))
    throw CaseError(fmt::format("--from {}: not a run folder (no summary.json and case.yaml)", source.string()));
  check_same_specimen(c, load_case(from.resolved_case()), source);
  const json done = json::parse(std::ifstream(from.summary())).value("stages", json::object());
  StartingPoint start{from.root, labels_up_to(c, stage), json::object()};
  for (const auto& label : start.labels) {
    if (!done.contains(label) || !fs::is_regular_file(from.checkpoint(label)))
      throw CaseError(fmt::format("--from {}: it did not complete stage {} with its checkpoint", source.string(), label));
    start.done[label] = done[label];
  }
  return start;
}

void take_up(const StartingPoint& start, const RunFolder& folder) {
  const RunFolder from = RunFolder::view(start.source);
  for (const auto& label : start.labels)
    for (const auto& file : {from.checkpoint(label), fs::path(from.checkpoint(label).string() + ".json")})
      if (fs::is_regular_file(file))
        fs::copy_file(file, folder.checkpoints() / file.filename(), fs::copy_options::overwrite_existing);
  copy_results(from.results(), folder.results(), start.labels);
}

}  // namespace cfddem
