// The shared-memory segment (Boost.Interprocess) that carries particle arrays.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <boost/interprocess/mapped_region.hpp>
#include <boost/interprocess/shared_memory_object.hpp>

#include "cfddem/wire/protocol.hpp"

namespace cfddem {

class Segment {
 public:
  // The coupler creates the segment (replacing a leftover of the same name) for
  // `capacity` particle slots and `cells` fluid cells.
  static Segment create(const std::string& name, std::uint64_t capacity, std::uint64_t cells = 0);
  // The children attach and check magic and layout version; throws with the reason.
  static Segment attach(const std::string& name);
  // Removes the named segment; safe to call when it does not exist.
  static void remove(const std::string& name);
  // A copy of the layout in this process's own memory, for the TCP transport (no name).
  static Segment create_private(std::uint64_t capacity, std::uint64_t cells = 0);
  // One part of the segment as bytes (with the header's fields of that part), and back;
  // `unpack` throws when the bytes do not fit this segment's layout.
  std::string pack(protocol::Part part) const;
  void unpack(protocol::Part part, const void* data, std::size_t size);

  protocol::SegmentHeader& header() const { return *header_; }
  const protocol::SlotArrays& slots() const { return layout_.slots; }
  const protocol::CellArrays& cells() const { return layout_.cells; }
  const protocol::ContactArrays& contacts() const { return layout_.contacts; }
  std::uint64_t capacity() const { return header_->capacity; }
  const std::string& name() const { return name_; }

 private:
  Segment(std::string name, boost::interprocess::mapped_region region);
  static Segment initialise(std::string name, boost::interprocess::mapped_region region, std::uint64_t capacity,
                            std::uint64_t cells);
  // The byte ranges of a part in the mapped memory.
  std::vector<std::pair<char*, std::size_t>> ranges(protocol::Part part) const;
  std::string name_;
  std::unique_ptr<boost::interprocess::mapped_region> region_;
  protocol::SegmentHeader* header_ = nullptr;
  protocol::Layout layout_{};
};

// Removes a segment when it goes out of scope, on every exit path of the owner.
class SegmentGuard {
 public:
  explicit SegmentGuard(std::string name) : name_(std::move(name)) {}
  ~SegmentGuard() { Segment::remove(name_); }
  SegmentGuard(const SegmentGuard&) = delete;
  SegmentGuard& operator=(const SegmentGuard&) = delete;

 private:
  std::string name_;
};

}  // namespace cfddem
