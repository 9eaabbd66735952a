// Snapshots of the whole scene for ParaView: particles, contacts and fluid cells at one
// moment, read from the segment and written into the current stage's group of
// results.h5 (stages/<stage>/snapshots/<k>/), with an XDMF index beside the file
// (results.xmf) that ParaView opens as one time series over every stage.
//
// ParaView's time is the run's timeline: each stage's snapshots follow the previous
// stage's, at the simulated time elapsed within the stage, so the branches of a
// programme (each restarting from the same checkpoint) play one after another. Only the
// run's very first state gets a snapshot at a stage's start; every other stage starts
// from a state an earlier snapshot already shows.
#pragma once

#include <H5Cpp.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cfddem/case/case.hpp"
#include "cfddem/wire/segment.hpp"

namespace cfddem {

class Snapshots {
 public:
  Snapshots(const Case& c, std::filesystem::path xdmf);
  // A stage begins at simulated time `start_time` [s] in `stage` of `file`.
  void begin_stage(H5::H5File& file, H5::Group& stage, double start_time);
  // Takes up a stage again where a checkpoint inside it left the snapshots (`state()`
  // then); snapshots written after that checkpoint are dropped.
  void resume_stage(H5::H5File& file, H5::Group& stage, const nlohmann::json& state);
  nlohmann::json state() const;
  // True until the run has its first snapshot.
  bool none_yet() const { return !offset_known_; }
  // The state in the segment now; the fluid's cells when the stage has a fluid.
  void write(const Segment& segment, bool with_fluid);

 private:
  void write_index(H5::H5File& file) const;

  const Case& case_;
  std::filesystem::path xdmf_;
  H5::H5File* file_ = nullptr;
  H5::Group snapshots_;  // the current stage's
  double start_time_ = 0;
  double offset_ = 0;  // timeline at the stage's start
  bool offset_known_ = false;
  int count_ = 0;  // snapshots of this stage so far
};

}  // namespace cfddem
