#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zmq.hpp>

#include "cfddem/wire/channel.hpp"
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

// A peer that connects to a CURVE endpoint without the run's keys (in the clear, or with
// keys of its own) is never handed a request: the coupler's requests all reach the child
// whose keys it made, and the Gatekeeper counts the refused handshake.
TEST(Channel, ACurveEndpointServesOnlyTheChildWithItsKeys) {
  zmq::context_t ctx;
  cfddem::curve::Gatekeeper gatekeeper(ctx);
  const auto coupler = cfddem::curve::make_key_pair();
  const cfddem::curve::ChildKeys child{coupler.public_key, cfddem::curve::make_key_pair()};
  gatekeeper.allow(child.own.public_key);
  cfddem::Client client(ctx, "dem_proc", "tcp://127.0.0.1:*", protocol::Role::Dem, nullptr, &coupler);
  const std::string ep = client.endpoint();

  zmq::context_t outside;
  zmq::socket_t plain(outside, zmq::socket_type::rep), stranger(outside, zmq::socket_type::rep);
  cfddem::curve::make_client(stranger, {coupler.public_key, cfddem::curve::make_key_pair()});
  for (auto* s : {&plain, &stranger}) {
    s->set(zmq::sockopt::linger, 0);
    s->connect(ep);
  }
  std::this_thread::sleep_for(300ms);  // their handshakes first
  int answered = 0;
  std::thread server_thread([&] {
    cfddem::Server server(ctx, ep, protocol::Role::Dem, nullptr, &child);
    server.serve([&](const protocol::Request&) {
      ++answered;
      return protocol::Reply{};
    });
  });
  try {
    for (int i = 0; i < 10; ++i) client.call(protocol::Request::read_state(), 5s, nothing);
    client.call(protocol::Request::shutdown(), 5s, nothing);
  } catch (const std::exception& e) {
    // The child waits for a shutdown that will not come: nothing can be joined.
    std::fprintf(stderr, "FAILED: a request went to a stranger and was never answered: %s\n", e.what());
    std::_Exit(1);
  }
  server_thread.join();
  EXPECT_EQ(answered, 11);
  zmq::pollitem_t items[] = {{static_cast<void*>(plain), 0, ZMQ_POLLIN, 0},
                             {static_cast<void*>(stranger), 0, ZMQ_POLLIN, 0}};
  EXPECT_EQ(zmq::poll(items, 2, 100ms), 0) << "a peer without the run's keys received a request";
  EXPECT_GE(gatekeeper.refused(), 1);
}

TEST(Curve, AKeyFileOthersMayReadIsRefused) {
  const std::string path = "/tmp/cfddem-test-keys-" + std::to_string(::getpid()) + ".json";
  const auto coupler = cfddem::curve::make_key_pair();
  cfddem::curve::write_child_keys(path, {coupler.public_key, cfddem::curve::make_key_pair()});
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_EQ(cfddem::curve::read_child_keys(path).coupler_public, coupler.public_key);
  ::chmod(path.c_str(), 0644);
  expect_error<std::runtime_error>([&] { cfddem::curve::read_child_keys(path); }, "may be read by others");
  std::remove(path.c_str());
}
