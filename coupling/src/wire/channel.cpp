#include "cfddem/wire/channel.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <cerrno>
#include <stdexcept>
#include <zmq_addon.hpp>

namespace cfddem {

namespace {
constexpr std::chrono::milliseconds kPollSlice{50};

// A message: its JSON, then one frame per part of the segment it carries.
void send_message(zmq::socket_t& s, const nlohmann::json& j, const Segment* carried,
                  const std::vector<protocol::Part>& parts) {
  const std::string text = j.dump();
  const bool more = carried && !parts.empty();
  s.send(zmq::buffer(text), more ? zmq::send_flags::sndmore : zmq::send_flags::none);
  if (!more) return;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string bytes = carried->pack(parts[i]);
    s.send(zmq::buffer(bytes), i + 1 < parts.size() ? zmq::send_flags::sndmore : zmq::send_flags::none);
  }
}

// Receives a whole message; returns its JSON and keeps the part frames in `frames`.
nlohmann::json receive_message(zmq::socket_t& s, std::vector<zmq::message_t>& frames) {
  frames.clear();
  if (!zmq::recv_multipart(s, std::back_inserter(frames))) throw std::runtime_error("interrupted receive");
  nlohmann::json j = nlohmann::json::parse(frames.front().to_string());
  frames.erase(frames.begin());
  return j;
}

// Writes the frames into the segment as `parts`; the two sides must agree on them.
void unpack_parts(Segment& segment, std::vector<zmq::message_t>& frames, const std::vector<protocol::Part>& parts,
                  const std::string& command) {
  if (frames.size() != parts.size())
    throw std::runtime_error(
        fmt::format("'{}' came with {} parts of the segment, {} expected", command, frames.size(), parts.size()));
  for (std::size_t i = 0; i < parts.size(); ++i) segment.unpack(parts[i], frames[i].data(), frames[i].size());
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

Client::Client(zmq::context_t& ctx, std::string peer_name, const std::string& endpoint, protocol::Role role,
               Segment* carried, const curve::KeyPair* keys)
    : peer_name_(std::move(peer_name)), socket_(ctx, zmq::socket_type::req), role_(role), carried_(carried) {
  socket_.set(zmq::sockopt::linger, 0);
  if (keys) curve::make_server(socket_, *keys);
  socket_.bind(endpoint);
  // Only this user's processes may connect to a run's IPC socket.
  const std::string ipc = "ipc://";
  if (endpoint.rfind(ipc, 0) == 0) ::chmod(endpoint.c_str() + ipc.size(), S_IRUSR | S_IWUSR);
}

std::string Client::endpoint() const { return socket_.get(zmq::sockopt::last_endpoint); }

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
  wait_for(ZMQ_POLLOUT, "connect to receive", protocol::command_name(request.command), deadline, alive);
  send_message(socket_, request, carried_, protocol::parts_sent(role_, request.command));
  wait_for(ZMQ_POLLIN, "answer", protocol::command_name(request.command), deadline, alive);
  std::vector<zmq::message_t> frames;
  auto reply = receive_message(socket_, frames).get<protocol::Reply>();
  if (!reply.ok)
    throw std::runtime_error(
        fmt::format("{} failed on '{}': {}", peer_name_, protocol::command_name(request.command), reply.error));
  if (carried_)
    unpack_parts(*carried_, frames, protocol::parts_returned(role_, request.command),
                 protocol::command_name(request.command));
  return reply;
}

Server::Server(zmq::context_t& ctx, const std::string& endpoint, protocol::Role role, Segment* carried,
               const curve::ChildKeys* keys)
    : socket_(ctx, zmq::socket_type::rep), role_(role), carried_(carried) {
  socket_.set(zmq::sockopt::linger, 0);
  if (keys) curve::make_client(socket_, *keys);
  socket_.connect(endpoint);
}

void Server::serve(const std::function<protocol::Reply(const protocol::Request&)>& handle) {
  for (bool running = true; running;) {
    protocol::Request request;
    protocol::Reply reply;
    std::vector<zmq::message_t> frames;
    try {
      request = receive_message(socket_, frames).get<protocol::Request>();
      if (carried_)
        unpack_parts(*carried_, frames, protocol::parts_sent(role_, request.command),
                     protocol::command_name(request.command));
      reply = handle(request);
    } catch (const std::exception& e) {
      reply.ok = false;
      reply.error = e.what();
    }
    // A failed command sends no parts back: the coupler stops at its error.
    send_message(socket_, reply, carried_,
                 reply.ok ? protocol::parts_returned(role_, request.command) : std::vector<protocol::Part>{});
    running = request.command != protocol::Command::Shutdown;
  }
}

}  // namespace cfddem
