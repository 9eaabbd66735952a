#include "cfddem/segment.hpp"

#include <cstring>
#include <stdexcept>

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
  const std::uint64_t contacts = protocol::kContactsPerSlot * capacity;
  const std::size_t bytes = protocol::segment_bytes(capacity, cells, contacts);
  shm.truncate(static_cast<bip::offset_t>(bytes));
  bip::mapped_region region(shm, bip::read_write);
  std::memset(region.get_address(), 0, bytes);
  auto* h = static_cast<protocol::SegmentHeader*>(region.get_address());
  h->magic = protocol::kMagic;
  h->layout_version = protocol::kLayoutVersion;
  h->capacity = capacity;
  h->cell_count = cells;
  h->contact_capacity = contacts;
  return Segment(name, std::move(region));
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
