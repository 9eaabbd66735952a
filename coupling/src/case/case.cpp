#include "readers.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include <arpa/inet.h>

#include "cfddem/models/fluid_solvers.hpp"
#include "cfddem/case/geometry.hpp"

namespace cfddem {

const char* face_name(Face f) {
  static const char* names[] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
  return names[static_cast<int>(f)];
}

std::vector<std::string> face_names() {
  std::vector<std::string> names;
  for (Face f : kFaces) names.push_back(face_name(f));
  return names;
}

std::optional<Face> face_from_name(const std::string& name) {
  for (Face f : kFaces)
    if (name == face_name(f)) return f;
  return std::nullopt;
}

std::uint64_t DemSpec::capacity() const {
  std::uint64_t n = 0;
  for (const auto& g : particles) n += g.positions.size() + static_cast<std::uint64_t>(g.count);
  return n;
}

double DemSpec::smallest_diameter() const {
  double d = INFINITY;
  for (const auto& g : particles) d = std::min(d, g.diameter);
  return d;
}

Box DemSpec::simulation_box() const {
  Box box = domain;
  const auto size = domain.size();
  for (Face f : kFaces) {
    const int a = face_axis(f);
    double margin = kSimulationBoxMargin * size[a];
    // A grain is removed before it could leave the box (LIGGGHTS stops on lost atoms).
    if (screen && screen->face == f) margin = std::max(margin, 2 * screen->removal_distance);
    (face_is_max(f) ? box.max[a] : box.min[a]) += face_is_max(f) ? margin : -margin;
  }
  return box;
}

double DemSpec::solid_volume() const {
  double v = 0;
  for (const auto& g : particles) v += (g.count + static_cast<double>(g.positions.size())) * sphere_volume(g.diameter / 2);
  return v;
}

double DemSpec::largest_diameter() const {
  double d = 0;
  for (const auto& g : particles) d = std::max(d, g.diameter);
  return d;
}


namespace {

// The element of a list that `key` names: its index, or the `name` of one of its elements
// (`stages[seepage]`, which still holds when a stage is added before it).
std::size_t list_element(const YAML::Node& list, const std::string& key, const std::string& text,
                         const std::string& file) {
  if (!key.empty() && std::all_of(key.begin(), key.end(), [](unsigned char c) { return std::isdigit(c); })) {
    const std::size_t idx = std::stoul(key);
    if (idx < list.size()) return idx;
    throw CaseError(fmt::format("{}: --set {}: {} is not an index of that list ({} elements)", file, text, key,
                                list.size()));
  }
  std::vector<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node name = list[i].IsMap() ? list[i]["name"] : YAML::Node();
    if (!name || !name.IsScalar()) continue;
    if (name.Scalar() == key) return i;
    names.push_back(name.Scalar());
  }
  throw CaseError(fmt::format("{}: --set {}: '{}' is not an index or a name of that list (names: {})", file, text,
                              key, names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "))));
}

// `a.b[2].c=value`, `a.b.2.c=value` or `stages[seepage].c=value`: walks or creates the
// path, the value parsed as YAML; `a.b=~` removes the key.
void apply_override(YAML::Node root, const std::string& text, const std::string& file) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw CaseError(fmt::format("--set {}: expected key=value", text));
  std::string path = text.substr(0, eq);
  std::replace(path.begin(), path.end(), '[', '.');
  path.erase(std::remove(path.begin(), path.end(), ']'), path.end());
  std::vector<std::string> keys;
  for (std::size_t start = 0;;) {
    const auto dot = path.find('.', start);
    keys.push_back(path.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node cur = chain.back();
    if (cur.IsSequence()) {
      chain.push_back(cur[list_element(cur, keys[i], text, file)]);
    } else {
      chain.push_back(cur[keys[i]]);
    }
  }
  YAML::Node value;
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw CaseError(fmt::format("--set {}: the value is not valid YAML ({})", text, e.msg));
  }
  YAML::Node parent = chain.back();
  if (parent.IsSequence()) {
    parent[list_element(parent, keys.back(), text, file)] = value;
  } else if (value.IsNull()) {
    parent.remove(keys.back());  // `key=~`: as if the case did not name it
  } else {
    parent[keys.back()] = value;
  }
}

}  // namespace

std::size_t Case::branch_point() const {
  const auto it = std::find_if(stages.begin(), stages.end(), [](const StageSpec& s) { return s.per_branch; });
  return static_cast<std::size_t>(it - stages.begin());
}

namespace {

TransportSpec read_transport(CaseReader r) {
  TransportSpec t;
  t.kind = r.choice("kind", "shared_memory", {"shared_memory", "tcp"});
  // Loopback unless the case names an interface: nothing else can reach a run by default.
  t.interface = r.optional<std::string>("interface", "127.0.0.1", "an IPv4 address, e.g. 10.0.0.1");
  in_addr address{};
  if (::inet_pton(AF_INET, t.interface.c_str(), &address) != 1)
    r.fail("interface", "an IPv4 address, e.g. 10.0.0.1", t.interface);
  r.done();
  return t;
}

ProcessSpec read_process(CaseReader r) {
  ProcessSpec p;
  p.ranks = r.optional<int>("ranks", 1, "a whole number of MPI ranks, at least 1");
  if (p.ranks < 1) r.fail("ranks", "a whole number of MPI ranks, at least 1", fmt::format("{}", p.ranks));
  if (!r.has("launcher")) {  // written as [] in the resolved case, which reads back the same
    YAML::Node none(YAML::NodeType::Sequence);
    none.SetStyle(YAML::EmitterStyle::Flow);
    r.raw("launcher") = none;
  }
  p.launcher = r.optional<std::vector<std::string>>("launcher", {}, "a list of words, e.g. [ip, netns, exec, b]");
  if (std::any_of(p.launcher.begin(), p.launcher.end(), [](const std::string& w) { return w.empty(); }))
    r.fail("launcher", "a list of non-empty words", fmt::format("[{}]", fmt::join(p.launcher, ", ")));
  r.done();
  return p;
}

}  // namespace

std::uint64_t Case::segment_slots() const { return std::max<std::uint64_t>(1, dem.capacity()); }
std::uint64_t Case::segment_cells() const { return fluid ? fluid->cell_count() : 0; }

namespace {

// The case file's YAML with the overrides applied.
YAML::Node read_root(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  const std::string file = path.string();
  if (!std::filesystem::is_regular_file(path)) throw CaseError(fmt::format("{}: no such case file", file));
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw CaseError(fmt::format("{}: not valid YAML: {}", file, e.what()));
  }
  if (!root.IsMap()) throw CaseError(fmt::format("{}: expected a mapping of keys at the top level", file));
  for (const auto& o : overrides) apply_override(root, o, file);
  return root;
}

}  // namespace

std::vector<std::string> skips_after(const std::filesystem::path& path, const std::vector<std::string>& overrides,
                                     const std::string& last) {
  const YAML::Node stages = read_root(path, overrides)["stages"];
  std::vector<std::string> names;
  for (std::size_t i = 0; stages.IsSequence() && i < stages.size(); ++i)
    names.push_back(stages[i]["name"] && stages[i]["name"].IsScalar() ? stages[i]["name"].Scalar() : "");
  const auto it = std::find(names.begin(), names.end(), last);
  if (it == names.end())
    throw CaseError(fmt::format("--until {}: {} has no stage of that name (its stages: {})", last, path.string(),
                                fmt::join(names, ", ")));
  std::vector<std::string> skips;
  for (auto i = static_cast<std::size_t>(it - names.begin()) + 1; i < names.size(); ++i)
    skips.push_back(fmt::format("stages[{}].skip=true", i));
  return skips;
}

namespace {

// The stages, each read by the engine and then by the actions that own its sections.
void read_stages(CaseReader& top, Case& c, ActionSections sections) {
  std::set<std::string> names;
  bool branches = false;  // a stage run once per branch, skipped or not
  for (auto& s : top.list("stages")) {
    // `skip: true` leaves a stage out (e.g. one that runs later from this one's checkpoint).
    const bool skip = s.optional<bool>("skip", false, "true or false");
    StageSpec stage = read_stage(s, c.dem, c.fluid, c.coupling_interval, c.branch_values);
    stage.skipped = skip;
    // Skipped stages count: a run cut short by --until has the model of the whole case.
    c.dem.contact.rolling_model = c.dem.contact.rolling_model || stage.rolling_friction.any_positive();
    read_action_sections(s, c, stage, sections);
    branches = branches || stage.per_branch;
    if (!names.insert(stage.name).second) s.fail("name", "a stage name used once", stage.name);
    // A child reads the case the coupler checked: it reads no sections, so it does not
    // know which stages branch, and the faces actions make pressure faces reach it with
    // begin_stage.
    if (sections == ActionSections::Read && stage.dem.stiffness_number > 0 && !stage.per_branch)
      fail_stiffness_without_branches(s.child("dem"));
    if (stage.fluid && !skip && sections == ActionSections::Read)
      check_fluid_boundaries(stage.boundaries, c.source.string(), s.path() + ".boundaries");
    if (!skip) c.stages.push_back(stage);
  }
  if (c.stages.empty()) top.fail("stages", "at least one stage without skip: true", "none");
  if (sections == ActionSections::Read && !c.branch_values.empty() && !branches)
    top.fail("confining_pressures", "a stage with servo target_stress: confining to use them",
             "none");
}

}  // namespace

Case load_case(const std::filesystem::path& path, const std::vector<std::string>& overrides,
               ActionSections sections) {
  const std::string file = path.string();
  YAML::Node root = read_root(path, overrides);
  CaseReader top(root, "", file);
  Case c;
  c.source = path;
  c.name = top.optional<std::string>("name", path.stem().string(), "a run name");
  c.dem = read_dem(top.child("dem"));
  if (top.has("fluid")) c.fluid = read_fluid(top.child("fluid"), c.dem);
  CaseReader coupling = top.child_or_empty("coupling");
  c.coupling_interval = coupling.optional<int>("interval", 100, "a positive whole number of DEM steps");
  if (c.coupling_interval <= 0)
    coupling.fail("interval", "a positive whole number of DEM steps", fmt::format("{}", c.coupling_interval));
  coupling.done();
  CaseReader sup = top.child_or_empty("supervision");
  c.supervision.reply_timeout = sup.positive("reply_timeout", 600.0, "a positive number [s]");
  c.supervision.checkpoint_interval = sup.positive("checkpoint_interval", 600.0, "a positive wall time [s]");
  sup.done();
  c.transport = read_transport(top.child_or_empty("transport"));
  CaseReader processes = top.child_or_empty("processes");
  c.dem_process = read_process(processes.child_or_empty("dem"));
  c.fluid_process = read_process(processes.child_or_empty("fluid"));
  for (const auto& [name, process] : {std::pair{"dem", &c.dem_process}, {"fluid", &c.fluid_process}})
    if (process->ranks > 1 && c.transport.kind == "tcp")
      processes.fail(name, "ranks: 1 with transport kind tcp (the ranks share the arrays through shared memory)",
                     fmt::format("ranks: {}", process->ranks));
  if (c.fluid_process.ranks > 1 && (!c.fluid || !fluid_solver(c.fluid->solver).decomposes))
    processes.fail("fluid", fmt::format("ranks: 1 unless fluid.solver is {} (a solver that decomposes its mesh)",
                                        fmt::join(decomposing_solvers(), " or ")),
                   fmt::format("ranks: {}", c.fluid_process.ranks));
  processes.done();
  if (top.has("confining_pressures")) {
    c.branch_values = top.required<std::vector<double>>("confining_pressures", "a list of positive stresses [Pa]");
    if (std::any_of(c.branch_values.begin(), c.branch_values.end(), [](double p) { return !(p > 0); }))
      top.fail("confining_pressures", "a list of positive stresses [Pa]",
               fmt::format("[{}]", fmt::join(c.branch_values, ", ")));
  }
  read_stages(top, c, sections);
  for (std::size_t i = 1; i < c.stages.size(); ++i)
    if (c.stages[i].grain_growth)
      top.fail(fmt::format("stage '{}'", c.stages[i].name),
               "grain_growth in the first stage only (the grains are placed at its initial_scale)",
               fmt::format("stage {} of the run", i + 1));
  check_stage_order(c, top);
  top.done();

  YAML::Emitter out;
  out << root;
  c.resolved_yaml = out.c_str();
  return c;
}

}  // namespace cfddem
