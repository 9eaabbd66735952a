#include <chrono>
#include <cstdio>
#include <thread>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zmq.hpp>

#include "cfddem/channel.hpp"
#include "expect_error.hpp"

using namespace std::chrono_literals;
namespace protocol = cfddem::protocol;

namespace {
// An ipc endpoint of this test process whose socket file goes when the test ends (the
// binding client leaves it behind). Declared before the client, it outlives it.
class TestEndpoint {
 public:
  explicit TestEndpoint(const char* what)
      : path_("/tmp/cfddem-test-" + std::string(what) + "-" + std::to_string(::getpid()) + ".ipc") {}
  ~TestEndpoint() { std::remove(path_.c_str()); }
  TestEndpoint(const TestEndpoint&) = delete;
  TestEndpoint& operator=(const TestEndpoint&) = delete;
  std::string uri() const { return "ipc://" + path_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};
void nothing() {}
}  // namespace

TEST(Channel, RequestAndReplyCarryCommandsAndValues) {
  zmq::context_t ctx;
  const TestEndpoint endpoint("roundtrip");
  const auto ep = endpoint.uri();
  cfddem::Client client(ctx, "peer", ep);
  std::thread server_thread([&] {
    cfddem::Server server(ctx, ep);
    server.serve([](const protocol::Request& r) {
      protocol::Reply reply;
      reply.values["steps_seen"] = static_cast<double>(r.steps);
      reply.profiles["z"] = {1.0, 2.0};
      return reply;
    });
  });
  const auto reply = client.call(protocol::Request::advance(77, 77e-5), 5s, nothing);
  EXPECT_DOUBLE_EQ(reply.values.at("steps_seen"), 77);
  EXPECT_EQ(reply.profiles.at("z").size(), 2u);
  client.call(protocol::Request::shutdown(), 5s, nothing);
  server_thread.join();
}

TEST(Channel, PeerErrorsArriveWithThePeersMessage) {
  zmq::context_t ctx;
  const TestEndpoint endpoint("error");
  const auto ep = endpoint.uri();
  cfddem::Client client(ctx, "dem_proc", ep);
  std::thread server_thread([&] {
    cfddem::Server server(ctx, ep);
    server.serve([](const protocol::Request& r) -> protocol::Reply {
      if (r.command == protocol::Command::Shutdown) return {};
      throw std::runtime_error("no wall named 'top'");
    });
  });
  try {
    client.call(protocol::Request::set_wall_motion(nlohmann::json::object()), 5s, nothing);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("dem_proc failed on 'set_wall_motion': no wall named 'top'"),
              std::string::npos) << e.what();
  }
  client.call(protocol::Request::shutdown(), 5s, nothing);
  server_thread.join();
}

TEST(Channel, SilentPeerTimesOutAndSupervisionInterrupts) {
  zmq::context_t ctx;
  const TestEndpoint silent_endpoint("silent"), watched_endpoint("watched");
  cfddem::Client silent(ctx, "cfd_native", silent_endpoint.uri());
  try {
    silent.call(protocol::Request::read_state(), 200ms, nothing);
    FAIL() << "no timeout";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cfd_native did not connect to receive 'read_state'"), std::string::npos) << e.what();
  }
  cfddem::Client watched(ctx, "dem_proc", watched_endpoint.uri());
  int polls = 0;
  expect_error<std::runtime_error>(
      [&] {
        watched.call(protocol::Request::read_state(), 10s, [&] { if (++polls == 3) throw std::runtime_error("dem_proc died"); });
      },
      "dem_proc died");
  EXPECT_EQ(polls, 3);
}

TEST(Channel, OnlyTheOwnerMayConnectToAnIpcEndpoint) {
  zmq::context_t ctx;
  const TestEndpoint endpoint("permissions");
  cfddem::Client client(ctx, "peer", endpoint.uri());
  struct stat st {};
  ASSERT_EQ(::stat(endpoint.path().c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
}
