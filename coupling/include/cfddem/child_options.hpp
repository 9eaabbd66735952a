// The command line every child process takes from the coupler.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace cfddem {

struct ChildOptions {
  std::string case_path;  // the resolved case in the run folder
  std::string endpoint;   // the coupler's ZeroMQ endpoint for this child
  std::string segment;    // the shared-memory segment's name
  std::string workdir;    // the child's own folder in the run folder
};

inline void add_child_options(CLI::App& app, ChildOptions& o) {
  app.add_option("--case", o.case_path, "resolved case file")->required();
  app.add_option("--endpoint", o.endpoint, "ZeroMQ endpoint of the coupler")->required();
  app.add_option("--segment", o.segment, "shared-memory segment name")->required();
  app.add_option("--workdir", o.workdir, "folder for this process's own files")->required();
}

}  // namespace cfddem
