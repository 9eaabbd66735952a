#include "results.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

namespace cfddem {

Results::Results(const std::filesystem::path& h5_path, bool append)
    : file_(h5_path.string(), append && std::filesystem::exists(h5_path) ? H5F_ACC_RDWR : H5F_ACC_TRUNC) {
  if (!file_.nameExists("/stages")) file_.createGroup("/stages");
}

void Results::begin_stage(const std::string& name) {
  const std::string path = "/stages/" + name;
  if (file_.nameExists(path)) file_.unlink(path);
  stage_ = file_.createGroup(path);
  stage_.createGroup("series");
  columns_.clear();
  datasets_.clear();
  rows_.clear();
}

std::map<std::string, double> Results::resume_stage(const std::string& name, std::size_t rows) {
  const std::string path = "/stages/" + name;
  if (!file_.nameExists(path) || !file_.nameExists(path + "/series"))
    throw std::runtime_error(fmt::format("{}: no stage {} to take up again", file_.getFileName(), name));
  stage_ = file_.openGroup(path);
  if (stage_.nameExists("profiles")) stage_.unlink("profiles");
  columns_.clear();
  datasets_.clear();
  rows_.assign(rows, {});
  const H5::Group series = stage_.openGroup("series");
  for (hsize_t i = 0; i < series.getNumObjs(); ++i) {
    columns_.push_back(series.getObjnameByIdx(i));
    datasets_.push_back(series.openDataSet(columns_.back()));
    hsize_t size[1] = {0};
    datasets_.back().getSpace().getSimpleExtentDims(size);
    if (size[0] < rows)
      throw std::runtime_error(fmt::format("{}: stage {} has {} rows of {}, the checkpoint saw {}", file_.getFileName(),
                                           name, size[0], columns_.back(), rows));
    std::vector<double> values(size[0]);
    if (size[0] > 0) datasets_.back().read(values.data(), H5::PredType::NATIVE_DOUBLE);
    const hsize_t kept[1] = {rows};
    datasets_.back().extend(kept);
    for (std::size_t r = 0; r < rows; ++r) rows_[r].push_back(values[r]);
  }
  file_.flush(H5F_SCOPE_GLOBAL);
  std::map<std::string, double> last;
  for (std::size_t c = 0; c < columns_.size() && rows > 0; ++c) last[columns_[c]] = rows_.back()[c];
  return last;
}

void Results::append(const std::map<std::string, double>& row) {
  if (columns_.empty()) {
    const hsize_t initial[1] = {0}, unlimited[1] = {H5S_UNLIMITED}, chunk[1] = {256};
    H5::DSetCreatPropList props;
    props.setChunk(1, chunk);
    for (const auto& kv : row) {
      columns_.push_back(kv.first);
      H5::DataSpace space(1, initial, unlimited);
      datasets_.push_back(stage_.createDataSet("series/" + kv.first, H5::PredType::NATIVE_DOUBLE, space, props));
    }
  }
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
