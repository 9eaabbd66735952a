#include "results_salvage.hpp"

#include <H5Cpp.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace cfddem {

namespace {

namespace fs = std::filesystem;

// An HDF5 identifier, closed with its own kind's close.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  hid_t id() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// Damage is expected here: HDF5's own printing of each failure is off while it is read.
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }

 private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

constexpr hsize_t kBlock = 256;  // rows read at a time: the series' chunk

// The names of a group's members (none when they cannot be read).
std::optional<std::vector<std::string>> members(hid_t file, const std::string& path) {
  const Handle group(H5Gopen2(file, path.c_str(), H5P_DEFAULT), H5Gclose);
  H5G_info_t info;
  if (!group.ok() || H5Gget_info(group.id(), &info) < 0) return std::nullopt;
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    std::array<char, 256> name{};
    if (H5Lget_name_by_idx(group.id(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT) < 0)
      return std::nullopt;
    names.emplace_back(name.data());
  }
  return names;
}

// Copies the objects of one file into another; in a file cut short and filled up with
// zeros (`end`: where its real bytes end), data stored past the cut reads as zeros, so
// an object whose storage reaches past it is not taken whole.
class Salvage {
 public:
  Salvage(hid_t from, hid_t to, haddr_t end) : from_(from), to_(to), end_(end) {}

  // The object at `path` (absolute, in both files), whole or in the parts that read.
  void object(const std::string& path) {
    if (!past_end(path) && H5Ocopy(from_, path.c_str(), to_, path.c_str(), H5P_DEFAULT, H5P_DEFAULT) >= 0) return;
    if (H5Lexists(to_, path.c_str(), H5P_DEFAULT) > 0) H5Ldelete(to_, path.c_str(), H5P_DEFAULT);
    H5O_info_t info;
    if (H5Oget_info_by_name(from_, path.c_str(), &info, H5P_DEFAULT) < 0) return lose(path, "unreadable");
    if (info.type == H5O_TYPE_GROUP && info.num_attrs == 0) return group(path);
    if (info.type == H5O_TYPE_DATASET) return series(path);
    lose(path, "unreadable");
  }

  std::vector<std::string> lost;

 private:
  void lose(const std::string& path, const std::string& how) { lost.push_back(fmt::format("{}: {}", path, how)); }

  // Whether anything under `path` is stored past the real end, or cannot be told.
  bool past_end(const std::string& path) const {
    if (end_ == HADDR_UNDEF) return false;
    H5O_info_t info;
    if (H5Oget_info_by_name(from_, path.c_str(), &info, H5P_DEFAULT) < 0 || info.addr >= end_) return true;
    if (info.type == H5O_TYPE_DATASET) return readable_rows(path) != std::numeric_limits<hsize_t>::max();
    if (info.type != H5O_TYPE_GROUP) return false;
    const auto names = members(from_, path);
    return !names ||
           std::any_of(names->begin(), names->end(), [&](const std::string& n) { return past_end(path + "/" + n); });
  }

  // Of a dataset: the rows before its first chunk stored past the real end (the largest
  // hsize_t when none is; 0 when its storage cannot be told or is contiguous past it).
  hsize_t readable_rows(const std::string& path) const {
    const Handle dataset(H5Dopen2(from_, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dataset.ok()) return 0;
    if (H5Dget_storage_size(dataset.id()) == 0) return std::numeric_limits<hsize_t>::max();
    if (const haddr_t at = H5Dget_offset(dataset.id()); at != HADDR_UNDEF)
      return at + H5Dget_storage_size(dataset.id()) <= end_ ? std::numeric_limits<hsize_t>::max() : 0;
    const Handle space(H5Dget_space(dataset.id()), H5Sclose);
    hsize_t chunks = 0;
    if (!space.ok() || H5Dget_num_chunks(dataset.id(), space.id(), &chunks) < 0) return 0;
    hsize_t rows = std::numeric_limits<hsize_t>::max();
    for (hsize_t i = 0; i < chunks; ++i) {
      std::array<hsize_t, H5S_MAX_RANK> offset{};
      unsigned filters = 0;
      haddr_t at = 0;
      hsize_t size = 0;
      if (H5Dget_chunk_info(dataset.id(), space.id(), i, offset.data(), &filters, &at, &size) < 0) return 0;
      if (at + size > end_) rows = std::min(rows, offset[0]);
    }
    return rows;
  }

  void group(const std::string& path) {
    const Handle created(H5Gcreate2(to_, path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!created.ok()) throw std::runtime_error(fmt::format("cannot create {} in the rebuilt file", path));
    const auto names = members(from_, path);
    if (!names) return lose(path + "/*", "its members unreadable");
    for (const auto& name : *names) object(path + "/" + name);
  }

  // A column of doubles kept up to its first unreadable row; any other dataset is lost.
  void series(const std::string& path) {
    const Handle dataset(H5Dopen2(from_, path.c_str(), H5P_DEFAULT), H5Dclose);
    const Handle space(dataset.ok() ? H5Dget_space(dataset.id()) : -1, H5Sclose);
    const Handle type(dataset.ok() ? H5Dget_type(dataset.id()) : -1, H5Tclose);
    hsize_t rows = 0;
    if (!space.ok() || !type.ok() || H5Sget_simple_extent_ndims(space.id()) != 1 ||
        H5Tequal(type.id(), H5T_NATIVE_DOUBLE) <= 0 || H5Sget_simple_extent_dims(space.id(), &rows, nullptr) < 0)
      return lose(path, "unreadable");
    const hsize_t stored = end_ == HADDR_UNDEF ? rows : std::min(rows, readable_rows(path));
    std::vector<double> values;
    for (hsize_t first = 0; first < stored; first += kBlock) {
      const hsize_t count = std::min(kBlock, stored - first);
      std::vector<double> block(count);
      const Handle memory(H5Screate_simple(1, &count, nullptr), H5Sclose);
      if (H5Sselect_hyperslab(space.id(), H5S_SELECT_SET, &first, nullptr, &count, nullptr) < 0 ||
          H5Dread(dataset.id(), H5T_NATIVE_DOUBLE, memory.id(), space.id(), H5P_DEFAULT, block.data()) < 0)
        break;
      values.insert(values.end(), block.begin(), block.end());
    }
    write_series(path, values);
    if (values.size() < rows) lose(path, fmt::format("rows {}-{} of {} unreadable", values.size(), rows - 1, rows));
  }

  void write_series(const std::string& path, const std::vector<double>& values) {
    const hsize_t rows = values.size(), unlimited = H5S_UNLIMITED;
    const Handle props(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    H5Pset_chunk(props.id(), 1, &kBlock);
    const Handle space(H5Screate_simple(1, &rows, &unlimited), H5Sclose);
    const Handle dataset(
        H5Dcreate2(to_, path.c_str(), H5T_NATIVE_DOUBLE, space.id(), H5P_DEFAULT, props.id(), H5P_DEFAULT), H5Dclose);
    if (!dataset.ok() ||
        (rows > 0 && H5Dwrite(dataset.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0))
      throw std::runtime_error(fmt::format("cannot write {} in the rebuilt file", path));
  }

  hid_t from_, to_;
  haddr_t end_;  // HADDR_UNDEF: the file is whole
};

// The end of the file as its superblock records it (0 when that cannot be read): a file
// cut short by a full disk ends before it, and HDF5 will not open it.
std::uintmax_t recorded_end(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 64> head{};
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  static constexpr std::array<unsigned char, 8> kSignature{0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (in.gcount() < 48 || !std::equal(kSignature.begin(), kSignature.end(), head.begin())) return 0;
  // Versions 0 and 1 give the size of addresses at byte 13 and the end of file as their
  // third address (after 24 bytes, 28 in version 1); versions 2 and 3 at byte 9 and 28.
  const int version = head[8];
  const std::size_t size = version < 2 ? head[13] : head[9];
  const std::size_t at = version < 2 ? (version == 0 ? 24 : 28) + 2 * size : 12 + 2 * size;
  if (size != 8 || at + size > static_cast<std::size_t>(in.gcount())) return 0;
  std::uintmax_t end = 0;
  for (std::size_t b = 0; b < size; ++b) end |= static_cast<std::uintmax_t>(head[at + b]) << (8 * b);
  return end;
}

// Runs `work` in a child process, which HDF5 reading damaged metadata may crash: its
// lines, or none when it crashed. A failure it reports (an exception) is thrown here.
std::optional<std::vector<std::string>> in_child(const std::function<void(std::vector<std::string>&)>& work) {
  int out[2];
  if (::pipe(out) != 0) throw std::runtime_error("cannot make a pipe to read the damaged results file");
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("cannot start a process to read the damaged results file");
  if (pid == 0) {
    ::close(out[0]);
    std::string text;
    int status = 0;
    try {
      const QuietErrors quiet;
      std::vector<std::string> lines;
      work(lines);
      for (const auto& l : lines) text += l + "\n";
    } catch (const std::exception& e) {
      text = e.what();
      status = 2;
    }
    for (std::size_t sent = 0; sent < text.size();) {
      const ssize_t n = ::write(out[1], text.data() + sent, text.size() - sent);
      if (n <= 0) ::_exit(3);
      sent += static_cast<std::size_t>(n);
    }
    ::_exit(status);
  }
  ::close(out[1]);
  std::string text;
  std::array<char, 4096> buffer{};
  for (ssize_t n; (n = ::read(out[0], buffer.data(), buffer.size())) > 0;) text.append(buffer.data(), n);
  ::close(out[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status)) return std::nullopt;
  if (WEXITSTATUS(status) != 0) throw std::runtime_error(text);
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// What the child processes tell: a stage's name, or something left out.
constexpr const char* kStage = "stage ";
constexpr const char* kLost = "lost ";

// The file's stages, or why they cannot be listed.
void list_stages(const fs::path& file_path, std::vector<std::string>& lines) {
  const Handle file(H5Fopen(file_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) return lines.push_back(std::string(kLost) + "the whole file: HDF5 cannot open it");
  const htri_t exists = H5Lexists(file.id(), "/stages", H5P_DEFAULT);
  const auto names = exists > 0 ? members(file.id(), "/stages") : std::nullopt;
  if (exists < 0 || (exists > 0 && !names)) return lines.push_back(std::string(kLost) + "/stages: unreadable");
  for (const auto& n : names.value_or(std::vector<std::string>{})) lines.push_back(kStage + n);
}

// Copies one stage of `from` into the new file `to`, saying what it left out.
void salvage_stage(const fs::path& from, haddr_t end, const std::string& stage, const fs::path& to,
                   std::vector<std::string>& lines) {
  const Handle source(H5Fopen(from.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  const Handle target(H5Fcreate(to.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!target.ok()) throw std::runtime_error(fmt::format("cannot create {}", to.string()));
  const Handle stages(H5Gcreate2(target.id(), "/stages", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  Salvage salvage(source.id(), target.id(), end);
  salvage.object("/stages/" + stage);
  for (const auto& l : salvage.lost) lines.push_back(kLost + l);
  if (H5Fflush(target.id(), H5F_SCOPE_GLOBAL) < 0)
    throw std::runtime_error(fmt::format("cannot write {}", to.string()));
}

// A file cut short, copied and filled with zeros to its recorded end, opens.
fs::path padded_copy(const fs::path& path) {
  const std::uintmax_t end = recorded_end(path);
  if (end <= fs::file_size(path)) return {};
  const auto padded = fs::path(path.string() + ".padded");
  fs::copy_file(path, padded, fs::copy_options::overwrite_existing);
  fs::resize_file(padded, end);
  return padded;
}

// The lines of a child, or what its crash lost.
std::vector<std::string> told(const std::optional<std::vector<std::string>>& lines, const std::string& what) {
  return lines ? *lines : std::vector<std::string>{fmt::format("{}{}: HDF5 crashed reading it", kLost, what)};
}

bool starts(const std::string& line, const char* prefix) { return line.rfind(prefix, 0) == 0; }

}  // namespace

std::vector<std::string> salvage_results(const fs::path& from, const fs::path& to) {
  std::vector<std::string> lost, listed = told(in_child([&](auto&l) { list_stages(from, l); }), "the whole file");
  fs::path source = from, padded;
  haddr_t end = HADDR_UNDEF;
  if (listed.size() == 1 && starts(listed[0], kLost) && !(padded = padded_copy(from)).empty()) {
    lost.push_back(fmt::format("the file ends at byte {} of {}", fs::file_size(from), recorded_end(from)));
    source = padded;
    end = fs::file_size(from);
    listed = told(in_child([&](auto& l) { list_stages(source, l); }), "the whole file");
  }
  const Handle target(H5Fcreate(to.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!target.ok()) throw std::runtime_error(fmt::format("cannot create {}", to.string()));
  const Handle group(H5Gcreate2(target.id(), "/stages", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  // Each stage in a process and a file of its own: a crash loses that stage alone, and
  // leaves no half-written file.
  for (const auto& line : listed) {
    if (!starts(line, kStage)) {
      lost.push_back(line.substr(std::string(kLost).size()));
      continue;
    }
    const std::string stage = line.substr(std::string(kStage).size());
    const fs::path part = to.string() + ".stage";
    const auto stage_lines = in_child([&](auto& l) { salvage_stage(source, end, stage, part, l); });
    for (const auto& l : told(stage_lines, "/stages/" + stage)) lost.push_back(l.substr(std::string(kLost).size()));
    if (stage_lines) {
      const Handle piece(H5Fopen(part.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
      const std::string path = "/stages/" + stage;
      if (!piece.ok() || (H5Lexists(piece.id(), path.c_str(), H5P_DEFAULT) > 0 &&
                          H5Ocopy(piece.id(), path.c_str(), target.id(), path.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0))
        throw std::runtime_error(fmt::format("cannot copy {} into {}", path, to.string()));
    }
    fs::remove(part);
  }
  if (!padded.empty()) fs::remove(padded);
  if (H5Fflush(target.id(), H5F_SCOPE_GLOBAL) < 0)
    throw std::runtime_error(fmt::format("cannot write {}", to.string()));
  return lost;
}

}  // namespace cfddem
