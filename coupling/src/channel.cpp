#include "cfddem/channel.hpp"

#include <sys/stat.h>

#include <cerrno>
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
// One poll slice; a signal that interrupts it counts as no event, so `alive` can say why.
int poll_once(zmq::pollitem_t& item) {
  try {
    return zmq::poll(&item, 1, kPollSlice);
  } catch (const zmq::error_t& e) {
    if (e.num() == EINTR) return 0;
    throw;
  }
}

}  // namespace

Client::Client(zmq::context_t& ctx, std::string peer_name, const std::string& endpoint)
    : peer_name_(std::move(peer_name)), socket_(ctx, zmq::socket_type::req) {
  socket_.set(zmq::sockopt::linger, 0);
  socket_.bind(endpoint);
  // Only this user's processes may connect to a run's IPC socket.
  const std::string ipc = "ipc://";
  if (endpoint.rfind(ipc, 0) == 0) ::chmod(endpoint.c_str() + ipc.size(), S_IRUSR | S_IWUSR);
}

// Waits for `events` on the socket in short slices, checking the peer between them.
void Client::wait_for(short events, const char* what, const std::string& command,
                      std::chrono::steady_clock::time_point deadline, const std::function<void()>& alive) {
  zmq::pollitem_t item{static_cast<void*>(socket_), 0, events, 0};
  while (poll_once(item) == 0) {
    alive();
    if (std::chrono::steady_clock::now() > deadline)
      throw PeerTimeout(fmt::format("{} did not {} '{}' in time", peer_name_, what, command));
  }
}

protocol::Reply Client::call(const protocol::Request& request, std::chrono::milliseconds timeout,
                             const std::function<void()>& alive) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  // A request socket blocks on send until its peer has connected: wait for that too.
  wait_for(ZMQ_POLLOUT, "connect to receive", request.command, deadline, alive);
  send_json(socket_, request);
  wait_for(ZMQ_POLLIN, "answer", request.command, deadline, alive);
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
