// A child process of the coupler (dem_proc, each fluid solver): the command line it
// takes, and its one start-up and serve loop.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "cfddem/case/case.hpp"
#include "cfddem/wire/protocol.hpp"
#include "cfddem/wire/segment.hpp"

namespace cfddem {

struct ChildOptions {
  std::string case_path;  // the resolved case in the run folder
  std::string endpoint;   // the coupler's ZeroMQ endpoint for this child
  std::string segment;    // the shared-memory segment's name (shared-memory transport)
  std::string workdir;    // the child's own folder in the run folder
  bool tcp = false;       // the arrays travel in the messages; the segment is this process's own
  std::string keys;       // with tcp: the file of the CURVE keys this process connects with
};

inline void add_child_options(CLI::App& app, ChildOptions& o) {
  app.add_option("--case", o.case_path, "resolved case file")->required();
  app.add_option("--endpoint", o.endpoint, "ZeroMQ endpoint of the coupler")->required();
  auto* segment = app.add_option("--segment", o.segment, "shared-memory segment name");
  auto* tcp = app.add_flag("--tcp", o.tcp, "arrays inside the messages (processes on different hosts)")->excludes(segment);
  app.add_option("--keys", o.keys, "CURVE key file (owner-only) for the TCP connection")->needs(tcp);
  app.add_option("--workdir", o.workdir, "folder for this process's own files")->required();
}

// The child works in its own folder: the paths it hands LIGGGHTS or OpenFOAM are taken
// relative to it, safe from spaces and other characters in the run folder's path (the
// coupler passes every path absolute).
inline void enter_workdir(ChildOptions& o) {
  std::filesystem::current_path(o.workdir);
  o.workdir = ".";
}

// The segment the coupler made, by name; or with the TCP transport this process's own
// copy, whose parts the channel keeps up to date.
inline Segment open_segment(const ChildOptions& o, const Case& c) {
  if (o.tcp) return Segment::create_private(c.segment_slots(), c.segment_cells());
  if (o.segment.empty()) throw std::runtime_error("--segment NAME or --tcp is needed");
  return Segment::attach(o.segment);
}

// What a child does with each request, made once its case and segment are there.
using ChildHandler = std::function<protocol::Reply(const protocol::Request&)>;
using MakeChildHandler = std::function<ChildHandler(const Case& c, Segment& segment, const ChildOptions& options)>;

// Every child's life: its command line, its own folder, the resolved case, the segment,
// its handler, then the coupler's requests until shutdown (ranks::serve_coupler, on
// every rank). Returns the exit status; an error is printed as "NAME: what" and gives 1.
int run_child(int argc, char** argv, const std::string& name, protocol::Role role, const MakeChildHandler& make);

}  // namespace cfddem
