#include <algorithm>
#include <stdexcept>

#include <boost/interprocess/mapped_region.hpp>
#include <boost/interprocess/shared_memory_object.hpp>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cfddem/wire/segment.hpp"

using cfddem::Segment;

namespace {
std::string unique_name(const char* what) { return std::string("cfddem-test-") + what + "-" + std::to_string(::getpid()); }
}  // namespace

TEST(Segment, AttachSeesWhatTheCreatorWrote) {
  const auto name = unique_name("attach");
  cfddem::SegmentGuard guard(name);
  Segment created = Segment::create(name, 10, 6);
  created.slots().position[3 * 7 + 2] = 0.125;
  created.slots().alive[7] = 1;
  created.header().dem_step = 42;
  Segment attached = Segment::attach(name);
  EXPECT_EQ(attached.capacity(), 10u);
  EXPECT_EQ(attached.header().cell_count, 6u);
  EXPECT_EQ(attached.header().contact_capacity, 10 * cfddem::protocol::kContactsPerSlot);
  EXPECT_EQ(attached.header().dem_step, 42u);
  EXPECT_EQ(attached.slots().alive[7], 1);
  EXPECT_DOUBLE_EQ(attached.slots().position[3 * 7 + 2], 0.125);
  // The last array ends inside the segment.
  EXPECT_LE(reinterpret_cast<char*>(attached.slots().alive + 10) - reinterpret_cast<char*>(&attached.header()),
            static_cast<long>(cfddem::protocol::segment_bytes(10, 6, 10 * cfddem::protocol::kContactsPerSlot)));
}

// Every array filled to its end with its own mark: none overlaps another.
TEST(Segment, ArraysDoNotOverlap) {
  const auto name = unique_name("overlap");
  cfddem::SegmentGuard guard(name);
  const std::uint64_t n = 5, cells = 7;
  Segment s = Segment::create(name, n, cells);
  const std::uint64_t contacts = s.header().contact_capacity;
  const auto& p = s.slots();
  const auto& c = s.cells();
  const auto& k = s.contacts();
  auto fill = [](double* a, std::uint64_t count, double mark) { std::fill(a, a + count, mark); };
  fill(p.radius, n, 1); fill(p.position, 3 * n, 2); fill(p.velocity, 3 * n, 3); fill(p.force_explicit, 3 * n, 4);
  fill(p.drag_coefficient, n, 5); fill(p.fluid_velocity, 3 * n, 6); fill(c.porosity, cells, 7);
  fill(c.pressure, cells, 8); fill(c.velocity, 3 * cells, 9); fill(k.normal_force, contacts, 10);
  std::fill(p.type, p.type + n, 11);
  std::fill(k.tags, k.tags + 2 * contacts, 12);
  std::fill(p.alive, p.alive + n, 13);
  Segment a = Segment::attach(name);
  auto all = [](const auto* x, std::uint64_t count, double mark) {
    return std::all_of(x, x + count, [mark](auto v) { return v == mark; });
  };
  EXPECT_TRUE(all(a.slots().radius, n, 1) && all(a.slots().position, 3 * n, 2) && all(a.slots().velocity, 3 * n, 3));
  EXPECT_TRUE(all(a.slots().force_explicit, 3 * n, 4) && all(a.slots().drag_coefficient, n, 5) &&
              all(a.slots().fluid_velocity, 3 * n, 6));
  EXPECT_TRUE(all(a.cells().porosity, cells, 7) && all(a.cells().pressure, cells, 8) &&
              all(a.cells().velocity, 3 * cells, 9));
  EXPECT_TRUE(all(a.contacts().normal_force, contacts, 10) && all(a.contacts().tags, 2 * contacts, 12));
  EXPECT_TRUE(all(a.slots().type, n, 11) && all(a.slots().alive, n, 13));
}

TEST(Segment, AttachRefusesAnotherLayoutVersion) {
  const auto name = unique_name("version");
  cfddem::SegmentGuard guard(name);
  Segment created = Segment::create(name, 4);
  created.header().layout_version = cfddem::protocol::kLayoutVersion + 1;
  try {
    Segment::attach(name);
    FAIL() << "attached a segment of another layout";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("layout version"), std::string::npos) << e.what();
  }
}

TEST(Segment, GuardRemovesTheSegment) {
  const auto name = unique_name("guard");
  {
    cfddem::SegmentGuard guard(name);
    Segment::create(name, 4);
  }
  // Gone from /dev/shm: attaching finds no such object.
  try {
    Segment::attach(name);
    FAIL() << "attached a removed segment";
  } catch (const boost::interprocess::interprocess_exception& e) {
    EXPECT_EQ(e.get_error_code(), boost::interprocess::not_found_error) << e.what();
  }
}

TEST(Segment, OnlyTheOwnerMayMapIt) {
  const auto name = unique_name("permissions");
  cfddem::SegmentGuard guard(name);
  Segment created = Segment::create(name, 10);
  struct stat st {};
  ASSERT_EQ(::stat(("/dev/shm/" + name).c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
}
