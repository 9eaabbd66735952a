#include "foam_case.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

extern char** environ;

namespace cfddem::cfd {

namespace {

namespace fs = std::filesystem;

void write_dictionary(const fs::path& path, const std::string& object, const std::string& body) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path);
  out << "// Written by cfddem from the case file; rewritten on every run.\n"
      << "FoamFile\n{\n    version 2.0;\n    format ascii;\n    class dictionary;\n"
      << fmt::format("    object {};\n}}\n\n", object) << body;
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
}

std::string control_dict(const FluidSpec& f) {
  // The coupler sets every step's length; nothing is written unless cfd_openfoam asks.
  return fmt::format(
      "application cfd_openfoam;\nstartFrom startTime;\nstartTime 0;\nstopAt endTime;\nendTime 1e30;\n"
      "deltaT {:.10g};\nwriteControl timeStep;\nwriteInterval 2147483647;\npurgeWrite 0;\n"
      "writeFormat ascii;\nwritePrecision 10;\nwriteCompression off;\ntimeFormat general;\n"
      "timePrecision 12;\nrunTimeModifiable false;\n",
      f.timestep);
}

// First-order upwind convection, as the native solver.
const char* kSchemes =
    "ddtSchemes { default Euler; }\n"
    "gradSchemes { default Gauss linear; }\n"
    "divSchemes { default none; div(phi,U) Gauss upwind; }\n"
    "laplacianSchemes { default Gauss linear corrected; }\n"
    "interpolationSchemes { default linear; }\n"
    "snGradSchemes { default corrected; }\n";

// The solvers named in the case; each reads the preconditioner or smoother it needs.
std::string solution_dict(const FluidSpec& f) {
  return fmt::format(
      "solvers\n{{\n"
      "    p {{ solver {}; preconditioner DIC; smoother GaussSeidel; tolerance 1e-12; relTol 0; }}\n"
      "    U {{ solver {}; preconditioner DILU; smoother GaussSeidel; tolerance 1e-12; relTol 0; }}\n}}\n\n"
      "PISO\n{{\n    nCorrectors {};\n    nNonOrthogonalCorrectors 0;\n    pRefCell 0;\n    pRefValue 0;\n}}\n",
      f.options.at("pressure_solver"), f.options.at("velocity_solver"), kPisoCorrectors);
}

std::string block_mesh_dict(const FluidSpec& f) {
  const Vec3 &lo = f.domain.min, &hi = f.domain.max;
  std::string vertices;
  for (int k = 0; k < 2; ++k)
    for (auto [i, j] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}})
      vertices += fmt::format("    ({:.12g} {:.12g} {:.12g})\n", i ? hi[0] : lo[0], j ? hi[1] : lo[1], k ? hi[2] : lo[2]);
  // Vertex quadruples of the faces x_min, x_max, y_min, y_max, z_min, z_max.
  const char* faces[] = {"0 4 7 3", "2 6 5 1", "1 5 4 0", "3 7 6 2", "0 3 2 1", "4 5 6 7"};
  std::string boundary;
  for (Face fc : kFaces)
    boundary += fmt::format("    {} {{ type patch; faces (({})); }}\n", face_name(fc), faces[static_cast<int>(fc)]);
  return fmt::format(
      "convertToMeters 1;\n\nvertices\n(\n{})\n;\n\nblocks\n(\n    hex (0 1 2 3 4 5 6 7) ({} {} {}) simpleGrading (1 1 1)\n);\n\n"
      "boundary\n(\n{});\n",
      vertices, f.cells[0], f.cells[1], f.cells[2], boundary);
}

// Slabs across the axis with the most cells; OpenFOAM's `simple` method needs no library
// beyond the one decomposePar always has.
std::string decompose_dict(const FluidSpec& f, int ranks) {
  const int axis = static_cast<int>(std::max_element(f.cells.begin(), f.cells.end()) - f.cells.begin());
  std::array<int, 3> n{1, 1, 1};
  n[axis] = ranks;
  return fmt::format("numberOfSubdomains {};\nmethod simple;\nsimpleCoeffs\n{{\n    n ({} {} {});\n    delta 0.001;\n}}\n",
                     ranks, n[0], n[1], n[2]);
}

void run_tool(const std::vector<std::string>& command, const std::string& folder) {
  std::vector<std::string> words = command;
  words.insert(words.begin() + 1, {"-case", folder});
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t pid;
  if (posix_spawnp(&pid, words[0].c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw std::runtime_error(fmt::format("cannot start OpenFOAM's {}: is it on PATH (Debian package openfoam)?", words[0]));
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(
        fmt::format("{} failed on {} (status {}); its output is in this log", words[0], folder, status));
}

int environment_number(std::initializer_list<const char*> names, int otherwise) {
  for (const char* name : names)
    if (const char* value = std::getenv(name)) return std::atoi(value);
  return otherwise;
}

}  // namespace

LaunchRank launch_rank() {
  return {environment_number({"OMPI_COMM_WORLD_RANK", "PMI_RANK"}, 0),
          environment_number({"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}, 1)};
}

void write_openfoam_case(const Case& c, const std::string& folder, int ranks) {
  const FluidSpec& f = *c.fluid;
  const fs::path root(folder);
  write_dictionary(root / "system/controlDict", "controlDict", control_dict(f));
  write_dictionary(root / "system/fvSchemes", "fvSchemes", kSchemes);
  write_dictionary(root / "system/fvSolution", "fvSolution", solution_dict(f));
  write_dictionary(root / "system/blockMeshDict", "blockMeshDict", block_mesh_dict(f));
  write_dictionary(root / "constant/transportProperties", "transportProperties",
                   fmt::format("rho [1 -3 0 0 0 0 0] {:.10g};\nnu [0 2 -1 0 0 0 0] {:.10g};\n", f.density,
                               f.viscosity / f.density));
  if (ranks > 1) write_dictionary(root / "system/decomposeParDict", "decomposeParDict", decompose_dict(f, ranks));
}

void make_mesh(const std::string& folder, int ranks) {
  run_tool({"blockMesh"}, folder);
  // -force: a resumed run's old processor folders go; only the mesh is decomposed (the
  // fields start in the solver).
  if (ranks > 1) run_tool({"decomposePar", "-force", "-time", "none"}, folder);
}

}  // namespace cfddem::cfd
