#include "packing.hpp"

#include <cmath>
#include <fstream>
#include <random>
#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

namespace cfddem::dem {

namespace {

// Attempts per grain before a region counts as full.
constexpr int kAttempts = 5000;

// Grains binned by centre in cubes of the largest diameter: an overlapping pair is
// always in neighbouring cubes.
class Bins {
 public:
  Bins(double cube, const Box& domain) : cube_(cube), origin_(domain.min) {}

  bool overlaps(const Vec3& p, double d, const std::vector<Grain>& grains) const {
    const auto c = cell(p);
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int k = -1; k <= 1; ++k) {
          const auto it = bins_.find(key({c[0] + i, c[1] + j, c[2] + k}));
          if (it == bins_.end()) continue;
          for (std::size_t g : it->second) {
            const auto& o = grains[g];
            const double reach = 0.5 * (d + o.diameter);
            double d2 = 0;
            for (int a = 0; a < 3; ++a) d2 += (p[a] - o.position[a]) * (p[a] - o.position[a]);
            if (d2 < reach * reach) return true;
          }
        }
    return false;
  }

  void add(const Vec3& p, std::size_t index) { bins_[key(cell(p))].push_back(index); }

 private:
  std::array<long, 3> cell(const Vec3& p) const {
    return {std::lround(std::floor((p[0] - origin_[0]) / cube_)), std::lround(std::floor((p[1] - origin_[1]) / cube_)),
            std::lround(std::floor((p[2] - origin_[2]) / cube_))};
  }
  static long key(const std::array<long, 3>& c) { return (c[0] + 1024) + 2048 * ((c[1] + 1024) + 2048 * (c[2] + 1024)); }

  double cube_;
  Vec3 origin_;
  std::unordered_map<long, std::vector<std::size_t>> bins_;
};

}  // namespace

std::vector<Grain> initial_packing(const DemSpec& dem, double scale) {
  std::vector<Grain> grains;
  Bins bins(dem.largest_diameter(), dem.domain);
  for (std::size_t gi = 0; gi < dem.particles.size(); ++gi) {
    const auto& g = dem.particles[gi];
    const int type = static_cast<int>(gi) + 1;
    const double diameter = scale * g.diameter;
    for (const auto& p : g.positions) {
      bins.add(p, grains.size());
      grains.push_back({type, diameter, g.density, p});
    }
    std::mt19937_64 random(g.seed);
    std::array<std::uniform_real_distribution<double>, 3> along;
    for (int a = 0; a < 3; ++a) along[a] = std::uniform_real_distribution<double>(g.region.min[a] + diameter / 2,
                                                                                 g.region.max[a] - diameter / 2);
    for (int n = 0; n < g.count; ++n) {
      int attempt = 0;
      Vec3 p{};
      do {
        if (++attempt > kAttempts)
          throw std::runtime_error(fmt::format(
              "dem.particles[{}] ({}): only {} of {} grains fit into its region without overlaps at {:g} of their "
              "diameter; give them a larger region, or a smaller grain_growth.initial_scale in the first stage",
              gi, g.name, n, g.count, scale));
        for (int a = 0; a < 3; ++a) p[a] = along[a](random);
      } while (bins.overlaps(p, diameter, grains));
      bins.add(p, grains.size());
      grains.push_back({type, diameter, g.density, p});
    }
  }
  return grains;
}

void write_data_file(const std::filesystem::path& path, const std::vector<Grain>& grains, std::size_t types,
                     const std::array<double, 6>& box) {
  std::ofstream out(path);
  out << fmt::format("cfddem initial packing\n\n{} atoms\n{} atom types\n\n", grains.size(), types);
  out << fmt::format("{:.12g} {:.12g} xlo xhi\n{:.12g} {:.12g} ylo yhi\n{:.12g} {:.12g} zlo zhi\n\nAtoms\n\n", box[0],
                     box[1], box[2], box[3], box[4], box[5]);
  // atom style granular: id type diameter density x y z
  for (std::size_t i = 0; i < grains.size(); ++i) {
    const auto& g = grains[i];
    out << fmt::format("{} {} {:.12g} {:.12g} {:.12g} {:.12g} {:.12g}\n", i + 1, g.type, g.diameter, g.density,
                       g.position[0], g.position[1], g.position[2]);
  }
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
}

}  // namespace cfddem::dem
