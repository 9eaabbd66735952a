#include "dem_session.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <liggghts/abstract_mesh.h>
#include <liggghts/atom.h>
#include <liggghts/fix_external.h>
#include <liggghts/fix_mesh.h>
#include <liggghts/fix_property_global.h>
#include <liggghts/fix.h>
#include <liggghts/lammps.h>
#include <liggghts/library.h>
#include <liggghts/modify.h>
#include <liggghts/update.h>
#include <mpi.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "cfddem/case/geometry.hpp"
#include "cfddem/processes/ranks.hpp"
#include "contacts.hpp"
#include "liggghts_script.hpp"

namespace cfddem::dem {

namespace {

// LIGGGHTS's screen, as a stdio stream that passes whole lines to this process's
// stdout (the coupler shows its tail when we die): every line during set-up, then only
// errors and warnings, so the per-interval thermo lines do not flood the log.
template <class Filter>
ssize_t filter_screen(void* cookie, const char* data, size_t size) {
  auto* f = static_cast<Filter*>(cookie);
  f->pending.append(data, size);
  for (std::size_t end; (end = f->pending.find('\n')) != std::string::npos;) {
    const std::string line = f->pending.substr(0, end + 1);
    f->pending.erase(0, end + 1);
    if (f->verbose || line.find("ERROR") != std::string::npos || line.find("WARNING") != std::string::npos)
      std::fwrite(line.data(), 1, line.size(), stdout);
  }
  return static_cast<ssize_t>(size);
}

void fluid_force_callback(void* self, LAMMPS_NS::bigint, int nlocal, int* tags, double**, double** force) {
  static_cast<const DemSession*>(self)->fill_fluid_force(nlocal, tags, force);
}

}  // namespace

DemSession::DemSession(const Case& c, Segment& segment, const std::filesystem::path& workdir)
    : case_(c), segment_(segment), workdir_(workdir) {
  const char* args[] = {"liggghts", "-screen", "/dev/null", "-log", "none"};
  void* handle = nullptr;
  lammps_open(5, const_cast<char**>(args), MPI_COMM_WORLD, &handle);
  lmp_ = static_cast<LAMMPS_NS::LAMMPS*>(handle);
  // LIGGGHTS calls MPI_Abort on an error: unbuffered streams get its own message out
  // before the process ends. Only rank 0 was given a screen; the others get one too, or
  // an error that one rank alone meets ("ERROR on proc K") would end the run unsaid.
  if (lmp_->screen) std::fclose(lmp_->screen);
  cookie_io_functions_t io{nullptr, filter_screen<ScreenFilter>, nullptr, nullptr};
  lmp_->screen = fopencookie(&screen_filter_, "w", io);
  std::setvbuf(lmp_->screen, nullptr, _IONBF, 0);
  std::setvbuf(stdout, nullptr, _IONBF, 0);

  set_up("");
}

// Builds the scene (from the case, or from a restart file), hooks the fluid force in
// and runs zero steps, which publishes the particles: the fluid sees them from the start.
void DemSession::set_up(const std::string& restart) {
  screen_filter_.verbose = true;
  // Rank 0 writes the files every rank's LIGGGHTS then reads.
  const auto& first = case_.stages.front();
  const double placement_scale = first.grain_growth ? first.grain_growth->initial_scale : 1.0;
  const auto commands = setup_commands(case_.dem, workdir_, restart, ranks::root(), placement_scale);
  if (ranks::root()) {
    std::ofstream script(workdir_ / (restart.empty() ? "setup.liggghts" : "restart.liggghts"));
    for (const auto& cmd : commands) script << cmd << "\n";
  }
  ranks::barrier();
  for (const auto& cmd : commands) command(cmd);
  auto* modify = lmp_->modify;
  auto* fix = static_cast<LAMMPS_NS::FixExternal*>(modify->fix[modify->find_fix(kFluidForceFix)]);
  fix->set_callback(fluid_force_callback, this);
  integrating_ = true;
  wall_velocities_ = {};
  screen_open_ = false;
  gravity_on_ = true;
  growth_rates_.clear();
  growth_ramps_ = full_size(case_.dem);
  friction_ = case_.dem.contact.friction;
  rolling_friction_ = case_.dem.contact.rolling_friction;
  youngs_modulus_ = case_.dem.contact.youngs_modulus;
  density_scale_ = 1;
  timestep_ = case_.dem.timestep;
  clock_ = {0, 0};
  removed_count_.assign(case_.dem.particles.size(), 0.0);
  removed_mass_.assign(case_.dem.particles.size(), 0.0);
  needs_setup_ = true;
  advance(0);
  screen_filter_.verbose = false;
}

// A LIGGGHTS restart file (particles, contact history, wall meshes where they are) and
// beside it what LIGGGHTS does not keep: the removed grains' tallies. Both are written
// under temporary names and renamed, the restart last: a restart file that exists is whole.
void DemSession::write_checkpoint(const std::string& path) {
  command(fmt::format("write_restart {}", liggghts_path(path + ".tmp")));
  if (!ranks::root()) return;  // LIGGGHTS's rank 0 writes the file
  const nlohmann::json tallies = {{"removed_count", removed_count_},
                                  {"removed_mass", removed_mass_},
                                  {"time", time()},
                                  {"density_scale", density_scale_}};
  {
    std::ofstream out(path + ".json.tmp");
    out << tallies.dump() << "\n";
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("cannot write {}.json.tmp", path));
  }
  std::filesystem::rename(path + ".json.tmp", path + ".json");
  std::filesystem::rename(path + ".tmp", path);
}

// The restart file keeps the grains' scaled masses; LIGGGHTS's time and gravity are
// brought back from beside it (a checkpoint of before they were kept: step x case's step).
void DemSession::read_checkpoint(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error(fmt::format("no restart file {}", path));
  std::ifstream tallies_file(path + ".json");
  const auto tallies = tallies_file ? nlohmann::json::parse(tallies_file) : nlohmann::json::object();
  command("clear");
  set_up(path);
  if (tallies.empty()) return;
  removed_count_ = tallies.at("removed_count").get<std::vector<double>>();
  removed_mass_ = tallies.at("removed_mass").get<std::vector<double>>();
  if (removed_count_.size() != case_.dem.particles.size())
    throw std::runtime_error(fmt::format("{}.json: tallies for {} particle groups, the case has {}", path,
                                         removed_count_.size(), case_.dem.particles.size()));
  if (tallies.contains("time")) clock_ = {tallies.at("time").get<double>(), lmp_->update->ntimestep};
  density_scale_ = tallies.value("density_scale", 1.0);
  if (density_scale_ != 1) {
    for (const auto& cmd : gravity_commands(case_.dem, density_scale_)) command(cmd);
    needs_setup_ = true;
  }
  // Gravity and growth are the stage's that goes on (begin_stage).
  publish_state();
}

DemSession::~DemSession() { lammps_close(lmp_); }

void DemSession::command(const std::string& text) {
  if (stage_log_.is_open()) stage_log_ << text << "\n";
  lammps_command(lmp_, const_cast<char*>(text.c_str()));
}

void DemSession::fill_fluid_force(int nlocal, const int* tags, double** force) const {
  if (!fluid_forces_) {
    for (int i = 0; i < nlocal; ++i) force[i][0] = force[i][1] = force[i][2] = 0;
    return;
  }
  const auto& s = segment_.slots();
  double** v = lmp_->atom->v;
  for (int i = 0; i < nlocal; ++i) {
    const auto k = static_cast<std::uint64_t>(tags[i] - 1);
    for (int a = 0; a < 3; ++a) force[i][a] = protocol::fluid_force(s, k, a, v[i][a]);
  }
}

void DemSession::begin_stage(int index, const std::map<std::string, double>& dem_settings) {
  if (index < 0 || index >= static_cast<int>(case_.stages.size()))
    throw std::runtime_error(fmt::format("no stage {} in the case", index));
  const StageSpec& stage = case_.stages[index];
  struct Recording {
    std::ofstream& log;
    ~Recording() { log.close(); }
  } recording{stage_log_};
  if (ranks::root()) {
    stage_log_.open(workdir_ / "stages.liggghts", std::ios::app);
    stage_log_ << "# stage " << stage.name << "\n";
  }
  fluid_forces_ = stage.fluid;
  if (case_.dem.screen && !stage.screen) remove_grains_in_transit();
  if (stage.screen != screen_open_) set_screen(stage.screen);
  if (stage.friction != friction_ || stage.rolling_friction != rolling_friction_) {
    for (const auto& cmd : pair_coefficient_commands(case_.dem, stage.friction, stage.rolling_friction)) command(cmd);
    friction_ = stage.friction;
    rolling_friction_ = stage.rolling_friction;
    needs_setup_ = true;
  }
  apply_dem_settings(from_dem_settings(dem_settings));
  set_gravity(stage.gravity);
  begin_growth(stage);
  if (stage.integrate != integrating_) {
    if (stage.integrate) {
      command(fmt::format("fix {} all nve/sphere", kIntegrationFix));
    } else {
      command(fmt::format("unfix {}", kIntegrationFix));
      command("velocity all set 0 0 0");
    }
    integrating_ = stage.integrate;
    needs_setup_ = true;
  }
}

// The stage's own modulus, step and inertia, applied to the specimen as it is.
void DemSession::apply_dem_settings(const StageDemSpec& dem) {
  if (dem.youngs_modulus != youngs_modulus_) {
    for (const auto& cmd : stiffness_commands(case_.dem, dem.youngs_modulus)) command(cmd);
    youngs_modulus_ = dem.youngs_modulus;
    needs_setup_ = true;
  }
  if (dem.density_scale != density_scale_) {
    for (const auto& cmd : density_commands(case_.dem, dem.density_scale)) command(cmd);
    density_scale_ = dem.density_scale;
    for (const auto& cmd : gravity_commands(case_.dem, gravity_on_ ? density_scale_ : INFINITY)) command(cmd);
    needs_setup_ = true;
  }
  if (dem.timestep != timestep_) {
    clock_ = {time(), lmp_->update->ntimestep};
    command(fmt::format("timestep {:.9g}", dem.timestep));
    timestep_ = dem.timestep;
    needs_setup_ = true;  // the integrator takes the step at its set-up
  }
}

// The weight of the true mass, or none. The gravity fix is redefined in its place, never
// removed: removing a fix defined before the wall meshes made the servo move another wall.
void DemSession::set_gravity(bool on) {
  if (on == gravity_on_) return;
  gravity_on_ = on;
  for (const auto& cmd : gravity_commands(case_.dem, on ? density_scale_ : INFINITY)) command(cmd);
  needs_setup_ = true;
}

// A stage's growth goes on from the diameters the grains have (a checkpoint inside the
// stage included), at the rate that takes them from the initial scale to full size in
// the growth's duration. A stage without growth needs them at full size.
void DemSession::begin_growth(const StageSpec& stage) {
  const auto now = group_diameters();
  if (!stage.grain_growth) {
    for (std::size_t g = 0; g < now.size(); ++g)
      if (now[g] > 0 && now[g] < case_.dem.particles[g].diameter * (1 - 1e-9))
        throw std::runtime_error(fmt::format(
            "stage {}: the {} grains are at {:.3g} of their diameter; the stage that grew them ended before its "
            "grain_growth.duration (give that stage no until rule, or a longer duration)",
            stage.name, case_.dem.particles[g].name, now[g] / case_.dem.particles[g].diameter));
    return;
  }
  growth_rates_.clear();
  for (const auto& g : case_.dem.particles)
    growth_rates_.push_back(g.diameter * (1 - stage.grain_growth->initial_scale) / stage.grain_growth->duration);
  for (const auto& cmd : growth_commands(case_.dem)) command(cmd);
  needs_setup_ = true;
}

// Every group's diameter now (0 for a group with no grain left), from any of its grains:
// a group's grains share one diameter.
std::vector<double> DemSession::group_diameters() const {
  std::vector<double> d(case_.dem.particles.size(), 0.0);
  const auto* atom = lmp_->atom;
  for (int i = 0; i < atom->nlocal; ++i) d[atom->type[i] - 1] = 2 * atom->radius[i];
  for (auto& x : d) x = ranks::max(x);
  return d;
}

// The next run's ramp of every group's diameter; true when the run brings every grain
// to its full size. LIGGGHTS sets its neighbour cut-off from the diameters at each set-up.
bool DemSession::grow_over(std::int64_t steps) {
  const auto now = group_diameters();
  bool grown = true;
  for (std::size_t g = 0; g < now.size(); ++g) {
    const double full = case_.dem.particles[g].diameter;
    const double from = now[g] > 0 ? now[g] : full;
    double to = from + growth_rates_[g] * static_cast<double>(steps) * timestep_;
    if (to >= full * (1 - 1e-12)) to = full;
    grown = grown && to == full;
    growth_ramps_[g] = {from, to};
  }
  define_motion();
  needs_setup_ = true;
  return grown;
}

double DemSession::time() const {
  return clock_.time + static_cast<double>(lmp_->update->ntimestep - clock_.step) * timestep_;
}

// Grains past the screen's removal plane leave before the run rather than after it: the
// run's set-up then rebuilds the neighbour lists, so what is read after it (the contacts
// above all) is of whole lists. Read after delete_atoms, which leaves no ghost grains,
// the contact compute counted pairs without them and then found them, and on two ranks
// aborted ("Attempt to add_pair, but number of pairs (nmax) is too small").
void DemSession::advance(std::int64_t steps) {
  if (screen_open_) remove_passed_particles();
  const bool completes_growth = !growth_rates_.empty() && grow_over(steps);
  command(fmt::format("run {} {}", steps, needs_setup_ ? "post no" : "pre no post no"));
  needs_setup_ = false;
  if (completes_growth) {
    for (const auto& cmd : growth_end_commands(case_.dem)) command(cmd);
    growth_rates_.clear();
    growth_ramps_ = full_size(case_.dem);
    needs_setup_ = true;
  }
  publish_state();
}

// Opens the screen face at the wall's current level, or closes it back into a wall.
void DemSession::set_screen(bool open) {
  const ScreenSpec& screen = *case_.dem.screen;
  command(fmt::format("unfix {}", kWallFix));
  if (screen_open_) {
    command(fmt::format("unfix {}", kScreenFix));
    command("region removal delete");
  }
  std::optional<double> level;
  if (open) {
    level = wall_position(screen.face);
    if (!level)
      throw std::runtime_error(fmt::format("the {} wall has no mesh on this process", face_name(screen.face)));
    const int axis = face_axis(screen.face);
    removal_level_ = *level + (face_is_max(screen.face) ? 1 : -1) * screen.removal_distance;
    std::array<std::string, 6> bounds{"INF", "INF", "INF", "INF", "INF", "INF"};
    bounds[2 * axis + (face_is_max(screen.face) ? 0 : 1)] = fmt::format("{:.12g}", removal_level_);
    command(fmt::format("region removal block {} units box", fmt::join(bounds, " ")));
  }
  for (const auto& cmd : wall_contact_commands(case_.dem, level)) command(cmd);
  screen_open_ = open;
  needs_setup_ = true;
}

// Particles that went through the screen and beyond the removal distance leave the
// simulation (their slots become holes); they are counted and weighed per group.
// delete_atoms drops every rank's ghost grains even when it deletes none, so it runs only
// when a grain is past the plane.
void DemSession::remove_passed_particles() {
  const ScreenSpec& screen = *case_.dem.screen;
  const int axis = face_axis(screen.face);
  const double outward = face_is_max(screen.face) ? 1.0 : -1.0;
  const auto* atom = lmp_->atom;
  double past = 0;
  for (int i = 0; i < atom->nlocal; ++i) past += outward * (atom->x[i][axis] - removal_level_) >= 0;
  if (ranks::sum(past) == 0) return;
  remove_and_count("delete_atoms region removal compress no");  // compress would renumber the tags, i.e. the slots
}

// When the screen has closed into a wall again (or a stage starts from a checkpoint
// written while it was open), the grains it let through that are still in or past its
// plane (ScreenSpec::passed) have left the specimen: they are removed and counted like
// the others, before the wall could close on them.
void DemSession::remove_grains_in_transit() {
  const ScreenSpec& screen = *case_.dem.screen;
  const auto level = wall_position(screen.face);
  if (!level) return;
  const int axis = face_axis(screen.face);
  const auto* atom = lmp_->atom;
  std::vector<double> tags;
  for (int i = 0; i < atom->nlocal; ++i)
    if (!screen.holds_group(case_.dem.particles[atom->type[i] - 1].name) &&
        screen.passed(atom->x[i][axis], *level, atom->radius[i]))
      tags.push_back(atom->tag[i]);
  std::string ids;
  for (double t : ranks::gather(tags)) ids += fmt::format(" {:.0f}", t);
  ids = ranks::broadcast(ids);
  if (ids.empty()) return;
  command("group in_transit id" + ids);
  remove_and_count("delete_atoms group in_transit compress no");
  command("group in_transit delete");
}

void DemSession::remove_and_count(const std::string& delete_command) {
  const auto* atom = lmp_->atom;
  const std::size_t groups = case_.dem.particles.size();
  std::vector<double> count(groups, 0), mass(groups, 0);
  auto tally = [&](double sign) {
    for (int i = 0; i < atom->nlocal; ++i) {
      count[atom->type[i] - 1] += sign;
      mass[atom->type[i] - 1] += sign * atom->rmass[i] / density_scale_;
    }
  };
  tally(1);
  command(delete_command);
  needs_setup_ = true;  // LAMMPS's delete_atoms leaves no ghost grains until a set-up
  tally(-1);
  ranks::sum(count);
  ranks::sum(mass);
  for (std::size_t g = 0; g < groups; ++g) {
    removed_count_[g] += count[g];
    removed_mass_[g] += mass[g];
  }
}

void DemSession::publish_state() {
  const auto& s = segment_.slots();
  auto& h = segment_.header();
  const std::uint64_t cap = h.capacity;
  // Each rank writes its own atoms into their slots, once rank 0 has cleared them all.
  if (ranks::root()) std::memset(s.alive, 0, cap);
  ranks::barrier();
  const auto* atom = lmp_->atom;
  for (int i = 0; i < atom->nlocal; ++i) {
    const std::size_t k = static_cast<std::size_t>(atom->tag[i] - 1);
    if (k >= cap)
      throw std::runtime_error(fmt::format("particle tag {} exceeds the segment's {} slots", atom->tag[i], cap));
    s.alive[k] = 1;
    s.type[k] = atom->type[i];
    s.radius[k] = atom->radius[i];
    for (int a = 0; a < 3; ++a) {
      s.position[3 * k + a] = atom->x[i][a];
      s.velocity[3 * k + a] = atom->v[i][a];
    }
  }
  const auto live = static_cast<std::uint64_t>(ranks::sum(atom->nlocal));  // every rank has written
  if (!ranks::root()) return;
  h.live_count = live;
  h.dem_step = static_cast<std::uint64_t>(lmp_->update->ntimestep);
  h.dem_time = time();
}

void DemSession::set_wall_motion(const nlohmann::json& walls) {
  for (const auto& [name, velocity] : walls.items()) {
    const auto face = face_from_name(name);
    if (!face)
      throw std::runtime_error(fmt::format("no wall named '{}' (walls: x_min x_max y_min y_max z_min z_max)", name));
    const Vec3 vel = velocity.get<Vec3>();
    if (!std::all_of(vel.begin(), vel.end(), [](double v) { return std::isfinite(v); }))
      throw std::runtime_error(fmt::format("wall {}: velocity is not finite", name));
    wall_velocities_[static_cast<int>(*face)] = vel;
  }
  define_motion();
}

void DemSession::define_motion() {
  for (const auto& cmd : motion_variable_commands(case_.dem, wall_velocities_, growth_ramps_)) command(cmd);
}

// The level of a wall's plane along its axis (any node of its mesh).
// (From whichever rank holds a piece of the mesh.)
std::optional<double> DemSession::wall_position(Face f) const {
  auto* mesh = static_cast<LAMMPS_NS::FixMesh*>(lmp_->modify->fix[lmp_->modify->find_fix(face_name(f))])->mesh();
  double node[3] = {-INFINITY, -INFINITY, -INFINITY};
  if (mesh->sizeLocal() > 0) mesh->node_slow(0, 0, node);
  const double level = ranks::max(node[face_axis(f)]);
  if (!std::isfinite(level)) return std::nullopt;
  return level;
}

observables::DemState DemSession::observables() {
  observables::DemState out;
  const auto* atom = lmp_->atom;
  double kinetic = 0, max_speed = 0, solid = 0;
  std::vector<double> per_group(case_.dem.particles.size(), 0.0), group_mass(per_group);
  for (int i = 0; i < atom->nlocal; ++i) {
    per_group[atom->type[i] - 1] += 1;
    group_mass[atom->type[i] - 1] += atom->rmass[i] / density_scale_;
    const double* v = atom->v[i];
    const double speed2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    kinetic += 0.5 * atom->rmass[i] / density_scale_ * speed2;  // of the true mass
    max_speed = std::max(max_speed, std::sqrt(speed2));
    solid += sphere_volume(atom->radius[i]);
  }
  ranks::sum(per_group);
  ranks::sum(group_mass);
  out.solid_volume = ranks::sum(solid);
  for (std::size_t g = 0; g < case_.dem.particles.size(); ++g)
    out.groups[case_.dem.particles[g].name] = {per_group[g], group_mass[g], removed_count_[g], removed_mass_[g]};
  out.particles = ranks::sum(atom->nlocal);
  out.kinetic_energy = ranks::sum(kinetic);
  out.max_particle_speed = ranks::max(max_speed);
  out.time = segment_.header().dem_time;
  for (Face f : kFaces) {
    const int i = static_cast<int>(f);
    const auto position = wall_position(f);
    if (!position) throw std::runtime_error(fmt::format("the {} wall has no mesh", face_name(f)));
    out.wall_position[i] = *position;
    for (int a = 0; a < 3; ++a) {
      auto* value = static_cast<double*>(lammps_extract_fix(lmp_, const_cast<char*>(face_name(f)), 0, 1, a, 0));
      if (!value) throw std::runtime_error(fmt::format("LIGGGHTS has no force on the {} wall", face_name(f)));
      out.wall_force[i][a] = *value;
      std::free(value);
    }
  }
  // Open, the screen face's mesh touches nothing: its plane carries the grains it holds.
  if (screen_open_) out.wall_force[static_cast<int>(case_.dem.screen->face)] = screen_force();
  return out;
}

// The grains' force on the open screen: minus what its plane exerted on each grain at the
// last step, which LIGGGHTS keeps per grain (the fix's store_force).
Vec3 DemSession::screen_force() const {
  const int id = lmp_->modify->find_fix(fmt::format("force_{}", kScreenFix).c_str());
  double** on_grain = id < 0 ? nullptr : lmp_->modify->fix[id]->array_atom;
  if (!on_grain && lmp_->atom->nlocal > 0) throw std::runtime_error("the open screen keeps no force per grain");
  std::vector<double> force(3, 0.0);
  for (int i = 0; i < lmp_->atom->nlocal; ++i)
    for (int a = 0; a < 3; ++a) force[a] -= on_grain[i][a];
  ranks::sum(force);
  return {force[0], force[1], force[2]};
}

// What LIGGGHTS's own property fixes hold per pair of groups, read back from them:
// contact.friction.<a>-<b> and contact.rolling_friction.<a>-<b> (with the rolling model).
void DemSession::write_pair_coefficients(std::map<std::string, double>& values) const {
  const auto& groups = case_.dem.particles;
  auto write = [&](const char* fix_id, const char* name) {
    const int index = lmp_->modify->find_fix(fix_id);
    if (index < 0) return;
    auto* fix = static_cast<LAMMPS_NS::FixPropertyGlobal*>(lmp_->modify->fix[index]);
    for (std::size_t a = 0; a < groups.size(); ++a)
      for (std::size_t b = a; b < groups.size(); ++b)
        values[fmt::format("contact.{}.{}-{}", name, groups[a].name, groups[b].name)] =
            fix->compute_array(static_cast<int>(a), static_cast<int>(b));
  };
  write(kFrictionFix, "friction");
  if (case_.dem.contact.rolling_model) write(kRollingFrictionFix, "rolling_friction");
}

// One table of what dem_proc does for each command; every command ends with the
// observables.
protocol::Reply DemSession::handle(const protocol::Request& r) {
  using protocol::Command;
  using Handler = void (*)(DemSession&, const protocol::Request&, protocol::Reply&);
  static const std::map<Command, Handler> table{
      {Command::BeginStage,
       [](DemSession& d, const protocol::Request& r, protocol::Reply& reply) {
         d.begin_stage(r.stage, r.dem_settings);
         d.write_pair_coefficients(reply.values);
       }},
      {Command::Advance,
       [](DemSession& d, const protocol::Request& r, protocol::Reply&) {
         if (r.steps <= 0) throw std::runtime_error("advance needs a positive number of steps");
         if (!r.walls.empty()) d.set_wall_motion(r.walls);
         d.advance(r.steps);
       }},
      {Command::SetWallMotion,
       [](DemSession& d, const protocol::Request& r, protocol::Reply&) { d.set_wall_motion(r.walls); }},
      {Command::WriteRestart,
       [](DemSession& d, const protocol::Request& r, protocol::Reply&) { d.write_checkpoint(r.path); }},
      {Command::ReadRestart,
       [](DemSession& d, const protocol::Request& r, protocol::Reply&) { d.read_checkpoint(r.path); }},
      {Command::ReadContacts,
       [](DemSession& d, const protocol::Request&, protocol::Reply& reply) {
         observables::write(read_contacts(d.lmp_, d.case_.dem, d.segment_), reply.values);
       }},
      {Command::ReadState, [](DemSession&, const protocol::Request&, protocol::Reply&) {}},
      {Command::Shutdown, [](DemSession&, const protocol::Request&, protocol::Reply&) {}},
  };
  protocol::Reply reply;
  table.at(r.command)(*this, r, reply);
  observables::write(observables(), reply.values);
  return reply;
}

}  // namespace cfddem::dem
