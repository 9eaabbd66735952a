// ZeroMQ's CURVE on the TCP transport: the coupler is the CURVE server of each child's
// connection and lets in only the children it made key pairs for, checked by a ZAP
// handler on its context; every message, the particle arrays among them, is encrypted.
// The keys are made anew for each run and reach a child in a file only the run's user
// can read.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include <zmq.hpp>

namespace cfddem::curve {

struct KeyPair {
  std::string public_key, secret_key;  // Z85 text, 40 characters each
};
KeyPair make_key_pair();

// What a child needs: the coupler's public key and its own pair.
struct ChildKeys {
  std::string coupler_public;
  KeyPair own;
};
// Written with owner-only permissions.
void write_child_keys(const std::filesystem::path& path, const ChildKeys& keys);
// Refuses a file that others than its owner may read.
ChildKeys read_child_keys(const std::filesystem::path& path);

// Before bind or connect.
void make_server(zmq::socket_t& socket, const KeyPair& coupler);
void make_client(zmq::socket_t& socket, const ChildKeys& keys);

// Answers ZeroMQ's authentication requests on one context (ZAP, RFC 27) in a thread of
// its own: a CURVE peer is let in when its public key is one `allow` was given, any
// other peer is refused. Made before the context's first CURVE server socket.
class Gatekeeper {
 public:
  explicit Gatekeeper(zmq::context_t& context);
  ~Gatekeeper();
  Gatekeeper(const Gatekeeper&) = delete;
  Gatekeeper& operator=(const Gatekeeper&) = delete;
  void allow(const std::string& public_key);
  // A new child of the coupler whose pair is `coupler`: its own pair made, let in, and
  // written to its key file at `path`.
  void admit_child(const KeyPair& coupler, const std::filesystem::path& path);
  // Handshakes refused so far.
  int refused() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace cfddem::curve
