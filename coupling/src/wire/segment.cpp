#include "cfddem/wire/segment.hpp"

#include <cstring>
#include <stdexcept>

#include <boost/interprocess/anonymous_shared_memory.hpp>
#include <fmt/format.h>

namespace bip = boost::interprocess;

namespace cfddem {

Segment::Segment(std::string name, bip::mapped_region region)
    : name_(std::move(name)), region_(std::make_unique<bip::mapped_region>(std::move(region))) {
  header_ = static_cast<protocol::SegmentHeader*>(region_->get_address());
  layout_ = protocol::map_segment(region_->get_address(), *header_);
}

Segment Segment::create(const std::string& name, std::uint64_t capacity, std::uint64_t cells) {
  remove(name);
  bip::permissions owner_only;
  owner_only.set_permissions(0600);  // other users may neither read nor write a run's arrays
  bip::shared_memory_object shm(bip::create_only, name.c_str(), bip::read_write, owner_only);
  shm.truncate(static_cast<bip::offset_t>(
      protocol::segment_bytes(capacity, cells, protocol::kContactsPerSlot * capacity)));
  return initialise(name, bip::mapped_region(shm, bip::read_write), capacity, cells);
}

Segment Segment::create_private(std::uint64_t capacity, std::uint64_t cells) {
  const std::size_t bytes = protocol::segment_bytes(capacity, cells, protocol::kContactsPerSlot * capacity);
  return initialise("", bip::anonymous_shared_memory(bytes), capacity, cells);
}

Segment Segment::initialise(std::string name, bip::mapped_region region, std::uint64_t capacity,
                            std::uint64_t cells) {
  std::memset(region.get_address(), 0, region.get_size());
  auto* h = static_cast<protocol::SegmentHeader*>(region.get_address());
  h->magic = protocol::kMagic;
  h->layout_version = protocol::kLayoutVersion;
  h->capacity = capacity;
  h->cell_count = cells;
  h->contact_capacity = protocol::kContactsPerSlot * capacity;
  return Segment(std::move(name), std::move(region));
}

std::vector<std::pair<char*, std::size_t>> Segment::ranges(protocol::Part part) const {
  using protocol::Part;
  const auto& h = *header_;
  const auto bytes = [](auto* p, std::uint64_t n) { return std::pair<char*, std::size_t>(reinterpret_cast<char*>(p), n * sizeof(*p)); };
  const auto& l = layout_;
  switch (part) {
    case Part::Particles:  // radius, position and velocity lie one after another
      return {bytes(l.slots.radius, 7 * h.capacity), bytes(l.slots.type, h.capacity), bytes(l.slots.alive, h.capacity)};
    case Part::Contacts:
      return {bytes(l.contacts.normal_force, h.contact_count), bytes(l.contacts.tags, 2 * h.contact_count)};
    case Part::Forces:  // force_explicit, drag_coefficient, fluid_velocity
      return {bytes(l.slots.force_explicit, 7 * h.capacity)};
    case Part::Cells:  // porosity, pressure, velocity
      return {bytes(l.cells.porosity, 5 * h.cell_count)};
  }
  return {};
}

std::string Segment::pack(protocol::Part part) const {
  std::string out(reinterpret_cast<const char*>(header_), sizeof(protocol::SegmentHeader));
  for (const auto& [data, size] : ranges(part)) out.append(data, size);
  return out;
}

void Segment::unpack(protocol::Part part, const void* data, std::size_t size) {
  using protocol::Part;
  if (size < sizeof(protocol::SegmentHeader))
    throw std::runtime_error(fmt::format("a message part of {} bytes holds no segment header", size));
  protocol::SegmentHeader from;
  std::memcpy(&from, data, sizeof from);
  auto& h = *header_;
  if (from.magic != protocol::kMagic || from.layout_version != h.layout_version || from.capacity != h.capacity ||
      from.cell_count != h.cell_count)
    throw std::runtime_error(fmt::format(
        "a message part has layout {} for {} slots and {} cells, this process has layout {}, {} slots and {} "
        "cells (do both processes read the same case?)", from.layout_version, from.capacity, from.cell_count,
        h.layout_version, h.capacity, h.cell_count));
  switch (part) {
    case Part::Particles: h.live_count = from.live_count, h.dem_step = from.dem_step, h.dem_time = from.dem_time; break;
    case Part::Contacts:
      if (from.contact_count > h.contact_capacity) throw std::runtime_error("a message part holds too many contacts");
      h.contact_count = from.contact_count, h.contacts_found = from.contacts_found;
      break;
    case Part::Forces: h.force_step = from.force_step; break;
    case Part::Cells: h.fluid_time = from.fluid_time; break;
  }
  const char* next = static_cast<const char*>(data) + sizeof from;
  std::size_t expected = sizeof from;
  for (const auto& range : ranges(part)) expected += range.second;
  if (size != expected)
    throw std::runtime_error(fmt::format("a message part has {} bytes, its layout needs {}", size, expected));
  for (const auto& [target, bytes] : ranges(part)) {
    std::memcpy(target, next, bytes);
    next += bytes;
  }
}

Segment Segment::attach(const std::string& name) {
  bip::shared_memory_object shm(bip::open_only, name.c_str(), bip::read_write);
  bip::mapped_region region(shm, bip::read_write);
  if (region.get_size() < sizeof(protocol::SegmentHeader))
    throw std::runtime_error(fmt::format("segment '{}' is too small to hold a header", name));
  const auto* h = static_cast<const protocol::SegmentHeader*>(region.get_address());
  if (h->magic != protocol::kMagic)
    throw std::runtime_error(fmt::format("segment '{}' is not a cfddem segment", name));
  if (h->layout_version != protocol::kLayoutVersion)
    throw std::runtime_error(fmt::format("segment '{}' has layout version {}, this program expects {}",
                                         name, h->layout_version, protocol::kLayoutVersion));
  if (region.get_size() < protocol::segment_bytes(h->capacity, h->cell_count, h->contact_capacity))
    throw std::runtime_error(fmt::format("segment '{}' is smaller than its capacity says", name));
  return Segment(name, std::move(region));
}

void Segment::remove(const std::string& name) { bip::shared_memory_object::remove(name.c_str()); }

}  // namespace cfddem
