// The particles' starting positions: given ones, and random overlap-free placement
// (random sequential addition) of the poured groups, reproducible from their seeds.
#pragma once

#include <filesystem>
#include <vector>

#include "cfddem/case/case.hpp"

namespace cfddem::dem {

struct Grain {
  int type;        // case group index + 1
  double diameter; // [m]
  double density;  // [kg/m3]
  Vec3 position;   // [m]
};

// Every group in case order: its listed positions, then `count` grains placed one by
// one at random inside its region (wholly inside it), none overlapping any grain placed
// before. Grains are placed at `scale` of their diameters (a stage grows them to full
// size). Throws, naming the group, when a grain finds no room.
std::vector<Grain> initial_packing(const DemSpec& dem, double scale = 1);

// The grains as a LIGGGHTS data file (atom style granular) with the given box.
void write_data_file(const std::filesystem::path& path, const std::vector<Grain>& grains, std::size_t types,
                     const std::array<double, 6>& box);

}  // namespace cfddem::dem
