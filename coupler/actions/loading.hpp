// What a stage's `loading` section holds, for the actions that measure the loading
// (its own file, loading.cpp, moves the walls).
#pragma once

namespace cfddem {

// The two walls normal to `axis` close at a constant strain rate of the wall box's length
// along it (true strain rate, compression positive).
struct LoadingSpec {
  int axis;            // 0, 1, 2 for x, y, z
  double strain_rate;  // [1/s]
};

}  // namespace cfddem
