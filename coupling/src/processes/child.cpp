#include "cfddem/processes/child.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <exception>

#include "cfddem/processes/ranks.hpp"

namespace cfddem {

int run_child(int argc, char** argv, const std::string& name, protocol::Role role, const MakeChildHandler& make) {
  CLI::App app{fmt::format("cfddem's {}, started by the coupler", name)};
  ChildOptions options;
  add_child_options(app, options);
  CLI11_PARSE(app, argc, argv);
  try {
    enter_workdir(options);
    const Case c = load_case(options.case_path, {}, ActionSections::Unread);
    Segment segment = open_segment(options, c);
    const ChildHandler handle = make(c, segment, options);
    ranks::serve_coupler(options, role, segment, handle);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
    return 1;
  }
  return 0;
}

}  // namespace cfddem
