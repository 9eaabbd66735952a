#include "results.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "results_salvage.hpp"

namespace cfddem {

namespace {

// The next free name beside `path` for a damaged file kept aside.
std::filesystem::path aside(const std::filesystem::path& path) {
  auto kept = std::filesystem::path(path).replace_extension(".damaged.h5");
  for (int k = 2; std::filesystem::exists(kept); ++k)
    kept = std::filesystem::path(path).replace_extension(fmt::format(".damaged.{}.h5", k));
  return kept;
}

// A resumed run writes into a fresh copy of its file; a damaged one is kept aside.
H5::H5File open_results(const std::filesystem::path& path, bool append, std::optional<Results::Rebuild>& rebuilt) {
  if (!append || !std::filesystem::exists(path)) return H5::H5File(path.string(), H5F_ACC_TRUNC);
  const auto fresh = std::filesystem::path(path.string() + ".rebuilding");
  std::vector<std::string> unreadable;
  try {
    unreadable = salvage_results(path, fresh);
  } catch (const std::exception& e) {
    std::error_code ignored;
    std::filesystem::remove(fresh, ignored);
    throw std::runtime_error(fmt::format("{} cannot be copied to take the run up again: {}", path.string(), e.what()));
  }
  if (!unreadable.empty()) {
    rebuilt = Results::Rebuild{aside(path), unreadable};
    std::filesystem::rename(path, rebuilt->kept_as);
  }
  std::filesystem::rename(fresh, path);
  return H5::H5File(path.string(), H5F_ACC_RDWR);
}

constexpr hsize_t kChunk = 256;  // rows

// Rows [from, to) of a column set to NaN, for rows it does not have.
void write_missing(H5::DataSet& dataset, hsize_t from, hsize_t to) {
  const hsize_t size[1] = {to}, offset[1] = {from}, count[1] = {to - from};
  dataset.extend(size);
  if (to == from) return;
  const std::vector<double> nan(to - from, NAN);
  H5::DataSpace file_space = dataset.getSpace();
  file_space.selectHyperslab(H5S_SELECT_SET, count, offset);
  dataset.write(nan.data(), H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, count), file_space);
}

}  // namespace

Results::Results(const std::filesystem::path& h5_path, bool append) : file_(open_results(h5_path, append, rebuilt_)) {
  if (!file_.nameExists("/stages")) file_.createGroup("/stages");
}

std::map<std::string, std::size_t> Results::stored_rows(const std::string& name) const {
  const std::string path = "/stages/" + name + "/series";
  std::map<std::string, std::size_t> rows;
  if (!file_.nameExists("/stages/" + name) || !file_.nameExists(path)) return rows;
  const H5::Group series = file_.openGroup(path);
  for (hsize_t i = 0; i < series.getNumObjs(); ++i) {
    hsize_t size[1] = {0};
    const std::string column = series.getObjnameByIdx(i);
    series.openDataSet(column).getSpace().getSimpleExtentDims(size);
    rows[column] = size[0];
  }
  return rows;
}

void Results::begin_stage(const std::string& name) {
  const std::string path = "/stages/" + name;
  if (file_.nameExists(path)) file_.unlink(path);
  stage_ = file_.createGroup(path);
  stage_.createGroup("series");
  columns_.clear();
  datasets_.clear();
  rows_.clear();
  columns_fixed_ = false;
}

void Results::resume_stage(const std::string& name, std::size_t rows) {
  const std::string path = "/stages/" + name;
  stage_ = file_.nameExists(path) ? file_.openGroup(path) : file_.createGroup(path);
  if (stage_.nameExists("profiles")) stage_.unlink("profiles");
  if (!stage_.nameExists("series")) stage_.createGroup("series");
  columns_.clear();
  datasets_.clear();
  rows_.assign(rows, {});
  columns_fixed_ = false;
  const H5::Group series = stage_.openGroup("series");
  for (hsize_t i = 0; i < series.getNumObjs(); ++i) {
    columns_.push_back(series.getObjnameByIdx(i));
    datasets_.push_back(series.openDataSet(columns_.back()));
    hsize_t size[1] = {0};
    datasets_.back().getSpace().getSimpleExtentDims(size);
    std::vector<double> values(size[0]);
    if (size[0] > 0) datasets_.back().read(values.data(), H5::PredType::NATIVE_DOUBLE);
    values.resize(rows, NAN);
    write_missing(datasets_.back(), std::min<hsize_t>(size[0], rows), rows);
    for (std::size_t r = 0; r < rows; ++r) rows_[r].push_back(values[r]);
  }
  file_.flush(H5F_SCOPE_GLOBAL);
}

void Results::add_column(const std::string& name) {
  const hsize_t initial[1] = {0}, unlimited[1] = {H5S_UNLIMITED}, chunk[1] = {kChunk};
  H5::DSetCreatPropList props;
  props.setChunk(1, chunk);
  H5::DataSpace space(1, initial, unlimited);
  columns_.push_back(name);
  datasets_.push_back(stage_.createDataSet("series/" + name, H5::PredType::NATIVE_DOUBLE, space, props));
  write_missing(datasets_.back(), 0, rows_.size());
  for (auto& r : rows_) r.push_back(NAN);
}

void Results::append(const std::map<std::string, double>& row) {
  if (!columns_fixed_)
    for (const auto& kv : row)
      if (std::find(columns_.begin(), columns_.end(), kv.first) == columns_.end()) add_column(kv.first);
  columns_fixed_ = true;
  std::vector<double> values;
  const hsize_t n = rows_.size();
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const auto it = row.find(columns_[c]);
    const double v = it == row.end() ? NAN : it->second;
    values.push_back(v);
    const hsize_t size[1] = {n + 1}, offset[1] = {n}, count[1] = {1};
    datasets_[c].extend(size);
    H5::DataSpace file_space = datasets_[c].getSpace();
    file_space.selectHyperslab(H5S_SELECT_SET, count, offset);
    H5::DataSpace memory(1, count);
    datasets_[c].write(&v, H5::PredType::NATIVE_DOUBLE, memory, file_space);
  }
  rows_.push_back(std::move(values));
  file_.flush(H5F_SCOPE_GLOBAL);
}

void Results::write_profiles(const std::map<std::string, std::vector<double>>& profiles) {
  H5::Group group = stage_.createGroup("profiles");
  for (const auto& [name, values] : profiles) {
    const hsize_t dims[1] = {values.size()};
    H5::DataSpace space(1, dims);
    group.createDataSet(name, H5::PredType::NATIVE_DOUBLE, space).write(values.data(), H5::PredType::NATIVE_DOUBLE);
  }
  file_.flush(H5F_SCOPE_GLOBAL);
}

nlohmann::json Results::stage_summary() const {
  nlohmann::json last = nlohmann::json::object(), tail = nlohmann::json::object();
  if (rows_.empty()) return {{"final", last}, {"mean_last_fifth", tail}};
  const std::size_t from = rows_.size() - std::max<std::size_t>(1, rows_.size() / 5);
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    double sum = 0;
    for (std::size_t r = from; r < rows_.size(); ++r) sum += rows_[r][c];
    last[columns_[c]] = rows_.back()[c];
    tail[columns_[c]] = sum / static_cast<double>(rows_.size() - from);
  }
  return {{"final", last}, {"mean_last_fifth", tail}, {"rows", rows_.size()}};
}

std::vector<double> Results::column(const std::string& name) const {
  const auto it = std::find(columns_.begin(), columns_.end(), name);
  std::vector<double> out;
  if (it == columns_.end()) return out;
  const auto c = static_cast<std::size_t>(it - columns_.begin());
  for (const auto& r : rows_) out.push_back(r[c]);
  return out;
}

void write_json_atomically(const std::filesystem::path& path, const nlohmann::ordered_json& j) {
  const auto tmp = path.string() + ".tmp";
  // Text from LIGGGHTS or OpenFOAM (an error message) need not be valid UTF-8: bad bytes
  // are replaced, not thrown on.
  const auto text = j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  {
    std::ofstream out(tmp);
    out << text << "\n";
    out.flush();
    if (!out) {
      const int error = errno;
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw std::runtime_error(fmt::format("cannot write {}: {}", tmp, std::strerror(error)));
    }
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace cfddem
