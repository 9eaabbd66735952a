// A process that is not one of the run's: it connects to a coupler's TCP endpoint as a
// child would (a reply socket), in the clear or with CURVE keys of its own and the
// coupler's public key, and counts the requests it is handed.
//   stranger ENDPOINT --seconds S [--coupler-key Z85]
// Prints `received N`.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <zmq.hpp>

#include "cfddem/wire/curve.hpp"

int main(int argc, char** argv) {
  CLI::App app{"a peer without the run's keys"};
  std::string endpoint, coupler_key;
  double seconds = 5;
  app.add_option("endpoint", endpoint, "the coupler's tcp://host:port")->required();
  app.add_option("--seconds", seconds, "how long to listen");
  app.add_option("--coupler-key", coupler_key, "the coupler's public key: try CURVE with keys of its own");
  CLI11_PARSE(app, argc, argv);
  zmq::context_t ctx;
  zmq::socket_t socket(ctx, zmq::socket_type::rep);
  socket.set(zmq::sockopt::linger, 0);
  if (!coupler_key.empty()) cfddem::curve::make_client(socket, {coupler_key, cfddem::curve::make_key_pair()});
  socket.connect(endpoint);
  int received = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  zmq::pollitem_t item{static_cast<void*>(socket), 0, ZMQ_POLLIN, 0};
  while (std::chrono::steady_clock::now() < end) {
    if (zmq::poll(&item, 1, std::chrono::milliseconds(50)) == 0) continue;
    zmq::message_t message;
    while (socket.recv(message, zmq::recv_flags::dontwait) && message.more()) {
    }
    ++received;
    // It answers nothing: a request it took is one the run never gets back.
  }
  fmt::print("received {}\n", received);
  return 0;
}
