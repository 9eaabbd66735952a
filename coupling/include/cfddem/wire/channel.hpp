// ZeroMQ request/reply between the coupler (client) and a child process (server).
// Small JSON commands travel here; particle arrays stay in shared memory, except with
// the TCP transport, where each side has its own copy of the segment and the parts a
// command reads or writes (protocol::parts_sent, parts_returned) follow its JSON as frames.
#pragma once

#include <chrono>
#include <functional>
#include <stdexcept>
#include <string>

#include <zmq.hpp>

#include "cfddem/wire/curve.hpp"
#include "cfddem/wire/protocol.hpp"
#include "cfddem/wire/segment.hpp"

namespace cfddem {

// The peer did not take or answer a request in time.
struct PeerTimeout : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Coupler side: binds the endpoint, sends one request at a time.
class Client {
 public:
  // `carried`: the coupler's copy of the segment when the arrays travel in the messages
  // to and from a peer of `role`; nullptr when both map the same segment. `keys`: the
  // coupler's CURVE pair, which makes the endpoint a CURVE server (curve.hpp).
  Client(zmq::context_t& ctx, std::string peer_name, const std::string& endpoint,
         protocol::Role role = protocol::Role::Dem, Segment* carried = nullptr, const curve::KeyPair* keys = nullptr);
  // Sends a request and waits for the reply. Between poll slices it calls `alive`,
  // which throws if the peer process has died; throws PeerTimeout on timeout and
  // std::runtime_error on a reply with ok == false (with the peer's own message).
  protocol::Reply call(const protocol::Request& request, std::chrono::milliseconds timeout,
                       const std::function<void()>& alive);
  const std::string& peer_name() const { return peer_name_; }
  // The endpoint as bound (a TCP endpoint's port chosen by the system: tcp://host:*).
  std::string endpoint() const;

 private:
  void wait_for(short events, const char* what, const std::string& command,
                std::chrono::steady_clock::time_point deadline, const std::function<void()>& alive);
  std::string peer_name_;
  zmq::socket_t socket_;
  protocol::Role role_;
  Segment* carried_;
};

// Child side: connects to the coupler's endpoint and answers requests.
class Server {
 public:
  // `carried`: this process's own copy of the segment with the TCP transport; `keys`:
  // the CURVE keys it connects with.
  Server(zmq::context_t& ctx, const std::string& endpoint, protocol::Role role = protocol::Role::Dem,
         Segment* carried = nullptr, const curve::ChildKeys* keys = nullptr);
  // Answers requests with `handle` until a shutdown request has been answered. An
  // exception from `handle` becomes a reply with ok == false and its message.
  void serve(const std::function<protocol::Reply(const protocol::Request&)>& handle);

 private:
  zmq::socket_t socket_;
  protocol::Role role_;
  Segment* carried_;
};

}  // namespace cfddem
