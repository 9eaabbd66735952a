#include "snapshots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <fstream>

namespace cfddem {

namespace {

namespace fs = std::filesystem;

template <class T>
const H5::PredType& h5_type();
template <>
const H5::PredType& h5_type<double>() {
  return H5::PredType::NATIVE_DOUBLE;
}
template <>
const H5::PredType& h5_type<std::int32_t>() {
  return H5::PredType::NATIVE_INT32;
}
template <>
const H5::PredType& h5_type<std::uint8_t>() {
  return H5::PredType::NATIVE_UINT8;
}

template <class T>
void write_array(H5::Group& g, const std::string& name, const std::vector<hsize_t>& dims, const std::vector<T>& data) {
  H5::DataSpace space(static_cast<int>(dims.size()), dims.data());
  g.createDataSet(name, h5_type<T>(), space).write(data.data(), h5_type<T>());
}

void write_attribute(H5::H5Object& o, const std::string& name, double value) {
  o.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace()).write(H5::PredType::NATIVE_DOUBLE, &value);
}

void write_attribute(H5::H5Object& o, const std::string& name, const std::string& value) {
  const H5::StrType type(H5::PredType::C_S1, std::max<std::size_t>(1, value.size()));
  o.createAttribute(name, type, H5::DataSpace()).write(type, value);
}

double read_attribute(const H5::H5Object& o, const std::string& name) {
  double v = 0;
  o.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &v);
  return v;
}

// Contact classes by the two groups' names in case order: coarse-coarse, coarse-fine, ...
std::vector<std::string> contact_classes(const DemSpec& dem) {
  std::vector<std::string> out;
  for (std::size_t a = 0; a < dem.particles.size(); ++a)
    for (std::size_t b = a; b < dem.particles.size(); ++b)
      out.push_back(dem.particles[a].name + "-" + dem.particles[b].name);
  return out;
}

// Index into contact_classes of LIGGGHTS types a and b (1-based, group order).
std::int32_t contact_class(int a, int b, int groups) {
  if (a > b) std::swap(a, b);
  --a, --b;
  return a * groups - a * (a - 1) / 2 + (b - a);
}

// Particles: rows in slot order; returns each slot's row (-1 for holes).
std::vector<std::int64_t> write_particles(H5::Group g, const Segment& segment, bool with_fluid) {
  const auto& s = segment.slots();
  std::vector<std::int64_t> row(segment.capacity(), -1);
  std::vector<double> position, radius, velocity, force;
  std::vector<std::int32_t> type, id;
  for (std::uint64_t k = 0; k < segment.capacity(); ++k) {
    if (!s.alive[k]) continue;
    row[k] = static_cast<std::int64_t>(id.size());
    id.push_back(static_cast<std::int32_t>(k + 1));
    type.push_back(s.type[k]);
    radius.push_back(s.radius[k]);
    for (int a = 0; a < 3; ++a) {
      const double v = s.velocity[3 * k + a];
      position.push_back(s.position[3 * k + a]);
      velocity.push_back(v);
      force.push_back(with_fluid ? protocol::fluid_force(s, k, a, v) : 0.0);
    }
  }
  const hsize_t n = id.size();
  // Each particle a vertex cell of its own: ParaView's XDMF 3 reader makes no cells without it.
  std::vector<std::int32_t> vertices(n);
  for (hsize_t i = 0; i < n; ++i) vertices[i] = static_cast<std::int32_t>(i);
  write_array(g, "vertices", {n}, vertices);
  write_array(g, "position", {n, 3}, position);
  write_array(g, "velocity", {n, 3}, velocity);
  write_array(g, "fluid_force", {n, 3}, force);
  write_array(g, "radius", {n}, radius);
  write_array(g, "type", {n}, type);
  write_array(g, "id", {n}, id);
  return row;
}

void write_contacts(H5::Group g, const Segment& segment, const std::vector<std::int64_t>& row, const DemSpec& dem) {
  const auto& c = segment.contacts();
  const auto& s = segment.slots();
  const int groups = static_cast<int>(dem.particles.size());
  std::vector<std::int32_t> ids, connectivity, klass;
  std::vector<double> force;
  for (std::uint64_t k = 0; k < segment.header().contact_count; ++k) {
    const std::int32_t a = c.tags[2 * k], b = c.tags[2 * k + 1];
    if (a < 1 || b < 1 || static_cast<std::uint64_t>(std::max(a, b)) > segment.capacity()) continue;
    const std::int64_t ra = row[a - 1], rb = row[b - 1];
    if (ra < 0 || rb < 0) continue;
    ids.insert(ids.end(), {a, b});
    connectivity.insert(connectivity.end(), {static_cast<std::int32_t>(ra), static_cast<std::int32_t>(rb)});
    klass.push_back(contact_class(s.type[a - 1], s.type[b - 1], groups));
    force.push_back(c.normal_force[k]);
  }
  double mean = 0;
  for (double f : force) mean += f / static_cast<double>(force.size());
  std::vector<std::uint8_t> strong;
  for (double f : force) strong.push_back(f > mean ? 1 : 0);
  const hsize_t m = force.size();
  write_array(g, "ids", {m, 2}, ids);
  write_array(g, "connectivity", {m, 2}, connectivity);
  write_array(g, "normal_force", {m}, force);
  write_array(g, "class", {m}, klass);
  write_array(g, "strong", {m}, strong);
  write_attribute(g, "classes", fmt::format("{}", fmt::join(contact_classes(dem), ",")));
  write_attribute(g, "found", static_cast<double>(segment.header().contacts_found));
}

void write_fluid(H5::Group g, const Segment& segment, const FluidSpec& f) {
  const auto& c = segment.cells();
  const std::size_t n = segment.header().cell_count;
  const hsize_t nx = f.cells[0], ny = f.cells[1], nz = f.cells[2];
  write_array(g, "porosity", {nz, ny, nx}, std::vector<double>(c.porosity, c.porosity + n));
  write_array(g, "pressure", {nz, ny, nx}, std::vector<double>(c.pressure, c.pressure + n));
  write_array(g, "velocity", {nz, ny, nx, 3}, std::vector<double>(c.velocity, c.velocity + 3 * n));
  write_attribute(g, "time", segment.header().fluid_time);
}

// One snapshot as the index needs it.
struct Entry {
  std::string path;  // of its group in the file
  std::string name;
  double timeline;
  hsize_t particles, contacts;
  bool fluid;
};

hsize_t rows_of(const H5::Group& g, const std::string& dataset) {
  hsize_t dims[4] = {0, 0, 0, 0};
  g.openDataSet(dataset).getSpace().getSimpleExtentDims(dims);
  return dims[0];
}

// Every snapshot in the file, in timeline order.
std::vector<Entry> scan(H5::H5File& file) {
  std::vector<Entry> out;
  const H5::Group stages = file.openGroup("/stages");
  for (hsize_t i = 0; i < stages.getNumObjs(); ++i) {
    const std::string stage = stages.getObjnameByIdx(i);
    const std::string base = "/stages/" + stage + "/snapshots";
    if (!file.nameExists(base)) continue;
    const H5::Group group = file.openGroup(base);
    for (hsize_t j = 0; j < group.getNumObjs(); ++j) {
      const std::string name = group.getObjnameByIdx(j);
      const H5::Group snap = group.openGroup(name);
      out.push_back({base + "/" + name, stage + " " + name, read_attribute(snap, "timeline"),
                     rows_of(snap.openGroup("particles"), "id"), rows_of(snap.openGroup("contacts"), "normal_force"),
                     snap.nameExists("fluid")});
    }
  }
  std::sort(out.begin(), out.end(), [](const Entry& a, const Entry& b) { return a.timeline < b.timeline; });
  return out;
}

std::string data_item(const std::string& h5, const std::string& path, const std::string& dims, const char* number,
                      int precision) {
  return fmt::format("<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">{}:{}</DataItem>",
                     dims, number, precision, h5, path);
}

// An array of a snapshot's group, as ParaView reads it: a scalar (width 1) or a vector.
struct Field {
  const char* name;
  int width;
  const char* number;
  int precision;
};

std::string dimensions(const std::string& count, int width) {
  return width == 1 ? count : fmt::format("{} {}", count, width);
}

// One uniform grid: its topology and geometry (`shape`), then an attribute per field of
// the group at `group`, `count` elements each, centred on nodes or cells.
std::string grid(const std::string& name, const std::string& shape, const std::string& h5, const std::string& group,
                 const std::string& count, const char* centre, std::initializer_list<Field> fields) {
  std::string xml = fmt::format("      <Grid Name=\"{}\" GridType=\"Uniform\">\n{}", name, shape);
  for (const Field& f : fields)
    xml += fmt::format("        <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"{}\">{}</Attribute>\n", f.name,
                       f.width == 1 ? "Scalar" : "Vector", centre,
                       data_item(h5, group + f.name, dimensions(count, f.width), f.number, f.precision));
  return xml + "      </Grid>\n";
}

// Grains (a vertex each) or contacts (a line between two grains each) over the grains'
// positions: `elements` of `nodes` nodes, listed in the group's array `connectivity`.
std::string point_grid(const Entry& e, const std::string& h5, const std::string& group, const char* topology,
                       std::size_t elements, int nodes, const char* connectivity, const char* centre,
                       std::initializer_list<Field> fields) {
  const std::string path = e.path + "/" + group + "/";
  const std::string count = std::to_string(elements);
  const std::string shape = fmt::format(
      "        <Topology TopologyType=\"{}\" NumberOfElements=\"{}\" NodesPerElement=\"{}\">{}</Topology>\n"
      "        <Geometry GeometryType=\"XYZ\">{}</Geometry>\n",
      topology, count, nodes, data_item(h5, path + connectivity, dimensions(count, nodes), "Int", 4),
      data_item(h5, e.path + "/particles/position", dimensions(std::to_string(e.particles), 3), "Float", 8));
  return grid(group, shape, h5, path, count, centre, fields);
}

std::string particles_grid(const Entry& e, const std::string& h5) {
  return point_grid(e, h5, "particles", "Polyvertex", e.particles, 1, "vertices", "Node",
                    {{"radius", 1, "Float", 8}, {"type", 1, "Int", 4}, {"id", 1, "Int", 4},
                     {"velocity", 3, "Float", 8}, {"fluid_force", 3, "Float", 8}});
}

std::string contacts_grid(const Entry& e, const std::string& h5) {
  return point_grid(e, h5, "contacts", "Polyline", e.contacts, 2, "connectivity", "Cell",
                    {{"normal_force", 1, "Float", 8}, {"class", 1, "Int", 4}, {"strong", 1, "UChar", 1}});
}

std::string fluid_grid(const Entry& e, const std::string& h5, const FluidSpec& f) {
  const auto& n = f.cells;
  const Vec3 lo = f.domain.min, size = f.domain.size();
  const char* vector3 = "<DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">";
  const std::string shape = fmt::format(
      "        <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"{} {} {}\"/>\n"
      "        <Geometry GeometryType=\"ORIGIN_DXDYDZ\">{}{:.12g} {:.12g} {:.12g}</DataItem>"
      "{}{:.12g} {:.12g} {:.12g}</DataItem></Geometry>\n",
      n[2] + 1, n[1] + 1, n[0] + 1, vector3, lo[2], lo[1], lo[0], vector3, size[2] / n[2], size[1] / n[1],
      size[0] / n[0]);
  return grid("fluid", shape, h5, e.path + "/fluid/", fmt::format("{} {} {}", n[2], n[1], n[0]), "Cell",
              {{"porosity", 1, "Float", 8}, {"pressure", 1, "Float", 8}, {"velocity", 3, "Float", 8}});
}

}  // namespace

Snapshots::Snapshots(const Case& c, fs::path xdmf) : case_(c), xdmf_(std::move(xdmf)) {}

void Snapshots::begin_stage(H5::H5File& file, H5::Group& stage, double start_time) {
  file_ = &file;
  snapshots_ = stage.createGroup("snapshots");
  start_time_ = start_time;
  count_ = 0;
  const auto existing = scan(file);
  offset_known_ = !existing.empty();
  offset_ = offset_known_ ? existing.back().timeline : 0.0;
}

void Snapshots::resume_stage(H5::H5File& file, H5::Group& stage, const nlohmann::json& state) {
  file_ = &file;
  snapshots_ = stage.nameExists("snapshots") ? stage.openGroup("snapshots") : stage.createGroup("snapshots");
  start_time_ = state.at("start_time");
  offset_ = state.at("offset");
  offset_known_ = state.at("offset_known");
  count_ = state.at("count");
  for (int k = static_cast<int>(snapshots_.getNumObjs()) - 1; k >= count_; --k)
    snapshots_.unlink(fmt::format("{:04d}", k));
  file_->flush(H5F_SCOPE_GLOBAL);
  write_index(file);
}

nlohmann::json Snapshots::state() const {
  return {{"start_time", start_time_}, {"offset", offset_}, {"offset_known", offset_known_}, {"count", count_}};
}

void Snapshots::write(const Segment& segment, bool with_fluid) {
  const double time = segment.header().dem_time;
  H5::Group g = snapshots_.createGroup(fmt::format("{:04d}", count_++));
  write_attribute(g, "time", time);
  write_attribute(g, "timeline", offset_ + (time - start_time_));
  const auto rows = write_particles(g.createGroup("particles"), segment, with_fluid);
  write_contacts(g.createGroup("contacts"), segment, rows, case_.dem);
  if (with_fluid) write_fluid(g.createGroup("fluid"), segment, *case_.fluid);
  offset_known_ = true;
  file_->flush(H5F_SCOPE_GLOBAL);
  write_index(*file_);
}

// The XDMF index of every snapshot in the file, replaced atomically.
void Snapshots::write_index(H5::H5File& file) const {
  const std::string h5 = fs::path(file.getFileName()).filename().string();
  std::string xml =
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
      "  <Grid Name=\"run\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Entry& e : scan(file)) {
    xml += fmt::format(
        "    <Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
        "      <Time Value=\"{:.12g}\"/>\n",
        e.name, e.timeline);
    xml += particles_grid(e, h5);
    if (e.contacts > 0) xml += contacts_grid(e, h5);
    if (e.fluid) xml += fluid_grid(e, h5, *case_.fluid);
    xml += "    </Grid>\n";
  }
  xml += "  </Grid>\n  </Domain>\n</Xdmf>\n";
  const fs::path tmp = xdmf_.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << xml;
    if (!out.flush()) throw std::runtime_error(fmt::format("could not write {}", tmp.string()));
  }
  fs::rename(tmp, xdmf_);
}

}  // namespace cfddem
