#include "cfddem/channel.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace cfddem {

namespace {
constexpr std::chrono::milliseconds kPollSlice{50};

void send_json(zmq::socket_t& s, const nlohmann::json& j) {
  const std::string text = j.dump();
  s.send(zmq::buffer(text), zmq::send_flags::none);
}

nlohmann::json receive_json(zmq::socket_t& s) {
  zmq::message_t msg;
  if (!s.recv(msg, zmq::recv_flags::none)) throw std::runtime_error("interrupted receive");
  return nlohmann::json::parse(msg.to_string());
}
}  // namespace

Client::Client(zmq::context_t& ctx, std::string peer_name, const std::string& endpoint)
    : peer_name_(std::move(peer_name)), socket_(ctx, zmq::socket_type::req) {
  socket_.set(zmq::sockopt::linger, 0);
  socket_.bind(endpoint);
}

protocol::Reply Client::call(const protocol::Request& request, std::chrono::milliseconds timeout,
                             const std::function<void()>& alive) {
  send_json(socket_, request);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  zmq::pollitem_t item{static_cast<void*>(socket_), 0, ZMQ_POLLIN, 0};
  while (zmq::poll(&item, 1, kPollSlice) == 0) {
    alive();
    if (std::chrono::steady_clock::now() > deadline)
      throw std::runtime_error(fmt::format("{} did not answer '{}' within {:.0f} s", peer_name_,
                                           request.command, timeout.count() / 1000.0));
  }
  auto reply = receive_json(socket_).get<protocol::Reply>();
  if (!reply.ok)
    throw std::runtime_error(fmt::format("{} failed on '{}': {}", peer_name_, request.command,
                                         reply.error));
  return reply;
}

Server::Server(zmq::context_t& ctx, const std::string& endpoint)
    : socket_(ctx, zmq::socket_type::rep) {
  socket_.set(zmq::sockopt::linger, 0);
  socket_.connect(endpoint);
}

void Server::serve(const std::function<protocol::Reply(const protocol::Request&)>& handle) {
  for (bool running = true; running;) {
    protocol::Request request;
    protocol::Reply reply;
    try {
      request = receive_json(socket_).get<protocol::Request>();
      reply = handle(request);
    } catch (const std::exception& e) {
      reply.ok = false;
      reply.error = e.what();
    }
    send_json(socket_, reply);
    running = request.command != protocol::command::kShutdown;
  }
}

}  // namespace cfddem
