// The run's results: one HDF5 file of time series (one group per stage, one dataset
// per column, flushed every row) and stage-end profiles; plus summary.json.
#pragma once

#include <H5Cpp.h>

#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace cfddem {

class Results {
 public:
  // What taking a damaged file up again left out: the damaged file, kept beside the new
  // one, and the parts of it that could not be read.
  struct Rebuild {
    std::filesystem::path kept_as;
    std::vector<std::string> unreadable;
  };
  // `append`: keep the stages already in an existing file (a resumed run). They are copied
  // into a fresh file (results_salvage.hpp), which replaces the old one.
  Results(const std::filesystem::path& h5_path, bool append);
  // Set when the old file was not read whole.
  const std::optional<Rebuild>& rebuilt() const { return rebuilt_; }
  // Rows of stage `name` the file holds, per column (none when it has no such stage).
  std::map<std::string, std::size_t> stored_rows(const std::string& name) const;
  // A stage of that name already in the file (cut short by a crash) is replaced.
  void begin_stage(const std::string& name);
  // Takes up a stage again after its first `rows` rows (those a checkpoint inside the
  // stage had seen; later ones are dropped). Rows the file lost are NaN.
  void resume_stage(const std::string& name, std::size_t rows);
  // Appends one row; the first row a stage gets from this process fixes its columns (a
  // taken-up stage gains those a damaged file lost), a missing value is NaN.
  void append(const std::map<std::string, double>& row);
  void write_profiles(const std::map<std::string, std::vector<double>>& profiles);
  // Last row and means over the last fifth of the stage's rows, for the summary.
  nlohmann::json stage_summary() const;
  // The current stage's values of one column so far (empty when there is no such column).
  std::vector<double> column(const std::string& name) const;
  // Rows of the current stage so far.
  std::size_t rows() const { return rows_.size(); }
  // The file and the current stage's group, for what is written beside the series.
  H5::H5File& file() { return file_; }
  H5::Group& stage_group() { return stage_; }

 private:
  void add_column(const std::string& name);

  std::optional<Rebuild> rebuilt_;  // before file_, which opening sets it
  H5::H5File file_;
  H5::Group stage_;
  bool columns_fixed_ = false;
  std::vector<std::string> columns_;
  std::vector<H5::DataSet> datasets_;
  std::vector<std::vector<double>> rows_;  // kept for the summary
};

// Writes `j` to `path` atomically (temporary file, then rename).
void write_json_atomically(const std::filesystem::path& path, const nlohmann::ordered_json& j);

}  // namespace cfddem
