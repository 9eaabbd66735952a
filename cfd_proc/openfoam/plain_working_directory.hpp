// OpenFOAM strips white space and quotes from every file name it makes, the working
// directory's included ("fileName::stripInvalid() called for invalid fileName"): where
// the path of the working directory holds some (a run folder "my runs/r 1"), this process
// works through a symbolic link of a plain name in the temporary directory, with PWD set
// to it, which OpenFOAM takes as the working directory. The link goes with the solver
// (one left by a killed process is a dangling link, replaced by the next of its pid).
#pragma once

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace cfddem::cfd {

class PlainWorkingDirectory {
 public:
  PlainWorkingDirectory() {
    namespace fs = std::filesystem;
    const fs::path here = fs::current_path();
    const std::string text = here.string();
    if (std::none_of(text.begin(), text.end(), [](unsigned char c) { return std::isspace(c) || c == '"' || c == '\''; }))
      return;
    link_ = fs::temp_directory_path() / fmt::format("cfddem-openfoam-{}", ::getpid());
    fs::remove(link_);
    fs::create_directory_symlink(here, link_);
    fs::current_path(link_);
    ::setenv("PWD", link_.c_str(), 1);
  }
  ~PlainWorkingDirectory() { remove(); }
  // OpenFOAM ends the process while its objects are destroyed (argList calls
  // UPstream::exit): the solver removes the link before that, once it wrote its last files.
  void remove() {
    std::error_code ignored;
    if (!link_.empty()) std::filesystem::remove(link_, ignored);
    link_.clear();
  }
  PlainWorkingDirectory(const PlainWorkingDirectory&) = delete;
  PlainWorkingDirectory& operator=(const PlainWorkingDirectory&) = delete;

 private:
  std::filesystem::path link_;
};

}  // namespace cfddem::cfd
