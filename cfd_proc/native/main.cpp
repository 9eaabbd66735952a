// cfd_native: the native fluid solver as a coupled process. Started by the coupler.
#include "native_solver.hpp"
#include "serve.hpp"

int main(int argc, char** argv) {
  return cfddem::cfd::serve(argc, argv, "native", [](const cfddem::Case& c, cfddem::Segment& segment,
                                                    const std::string&) {
    return std::make_unique<cfddem::cfd::NativeSolver>(c, segment);
  });
}
