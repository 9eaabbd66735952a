#include <stdexcept>

#include <boost/interprocess/mapped_region.hpp>
#include <boost/interprocess/shared_memory_object.hpp>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cfddem/segment.hpp"

using cfddem::Segment;

namespace {
std::string unique_name(const char* what) { return std::string("cfddem-test-") + what + "-" + std::to_string(::getpid()); }
}  // namespace

TEST(Segment, AttachSeesWhatTheCreatorWrote) {
  const auto name = unique_name("attach");
  cfddem::SegmentGuard guard(name);
  Segment created = Segment::create(name, 10);
  created.slots().position[3 * 7 + 2] = 0.125;
  created.slots().alive[7] = 1;
  created.header().dem_step = 42;
  Segment attached = Segment::attach(name);
  EXPECT_EQ(attached.capacity(), 10u);
  EXPECT_EQ(attached.header().dem_step, 42u);
  EXPECT_EQ(attached.slots().alive[7], 1);
  EXPECT_DOUBLE_EQ(attached.slots().position[3 * 7 + 2], 0.125);
  // The last array ends inside the segment.
  EXPECT_LE(reinterpret_cast<char*>(attached.slots().alive + 10) - reinterpret_cast<char*>(&attached.header()),
            static_cast<long>(cfddem::protocol::segment_bytes(10)));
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
  EXPECT_ANY_THROW(Segment::attach(name));
}

TEST(Segment, OnlyTheOwnerMayMapIt) {
  const auto name = unique_name("permissions");
  cfddem::SegmentGuard guard(name);
  Segment created = Segment::create(name, 10);
  struct stat st {};
  ASSERT_EQ(::stat(("/dev/shm/" + name).c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
}
