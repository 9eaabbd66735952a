// cfd_openfoam: sets up OpenFOAM's environment and becomes cfd_openfoam_solver. OpenFOAM's
// libraries read etc/controlDict (found through FOAM_ETC) while they load, before any
// main() runs, so the variables must be in place before the solver's executable starts.
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

int main(int, char** argv) {
  // A user's own OpenFOAM environment (its bashrc sourced) is kept as it is.
  setenv("WM_PROJECT_DIR", CFDDEM_FOAM_PROJECT_DIR, 0);
  setenv("FOAM_ETC", CFDDEM_FOAM_PROJECT_DIR "/etc", 0);
  // No floating-point trapping: a diverging fluid is reported as such by the solver.
  setenv("FOAM_SIGFPE", "false", 1);
  char self[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof(self) - 1);
  if (n <= 0) {
    std::perror("cfd_openfoam: cannot find its own executable");
    return 1;
  }
  self[n] = '\0';
  const std::string solver = std::string(self) + "_solver";
  execv(solver.c_str(), argv);
  std::fprintf(stderr, "cfd_openfoam: cannot start %s: %s\n", solver.c_str(), std::strerror(errno));
  return 1;
}
