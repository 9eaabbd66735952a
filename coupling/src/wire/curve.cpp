#include "cfddem/wire/curve.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>
#include <zmq_addon.hpp>

namespace cfddem::curve {

namespace fs = std::filesystem;

KeyPair make_key_pair() {
  std::array<char, 41> public_key{}, secret_key{};
  if (zmq_curve_keypair(public_key.data(), secret_key.data()) != 0)
    throw std::runtime_error(
        fmt::format("cannot make CURVE keys: {} (libzmq without libsodium?)", zmq_strerror(errno)));
  return {public_key.data(), secret_key.data()};
}

void write_child_keys(const fs::path& path, const ChildKeys& keys) {
  const std::string text = nlohmann::json{
      {"coupler_public", keys.coupler_public},
      {"public", keys.own.public_key},
      {"secret",
       keys.own.secret_key}}.dump();
  fs::remove(path);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, S_IRUSR | S_IWUSR);
  if (fd < 0) throw std::runtime_error(fmt::format("cannot write the key file {}: {}", path.string(), strerror(errno)));
  const bool written = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  if (::close(fd) != 0 || !written)
    throw std::runtime_error(fmt::format("cannot write the key file {}", path.string()));
}

ChildKeys read_child_keys(const fs::path& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0)
    throw std::runtime_error(fmt::format("no key file {}: {}", path.string(), strerror(errno)));
  if (info.st_mode & (S_IRWXG | S_IRWXO))
    throw std::runtime_error(fmt::format("the key file {} may be read by others than its owner", path.string()));
  try {
    const auto j = nlohmann::json::parse(std::ifstream(path));
    return {j.at("coupler_public"), {j.at("public"), j.at("secret")}};
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("the key file {} is not one the coupler wrote: {}", path.string(), e.what()));
  }
}

void make_server(zmq::socket_t& socket, const KeyPair& coupler) {
  socket.set(zmq::sockopt::curve_server, 1);
  socket.set(zmq::sockopt::curve_secretkey, coupler.secret_key);
  // Every handshake goes to the Gatekeeper, whatever the domain.
  socket.set(zmq::sockopt::zap_domain, "cfddem");
}

void make_client(zmq::socket_t& socket, const ChildKeys& keys) {
  socket.set(zmq::sockopt::curve_serverkey, keys.coupler_public);
  socket.set(zmq::sockopt::curve_publickey, keys.own.public_key);
  socket.set(zmq::sockopt::curve_secretkey, keys.own.secret_key);
}

struct Gatekeeper::State {
  explicit State(zmq::context_t& context) : socket(context, zmq::socket_type::rep) {
    socket.set(zmq::sockopt::linger, 0);
    socket.bind("inproc://zeromq.zap.01");
  }
  zmq::socket_t socket;  // used by the thread alone once it runs
  std::mutex mutex;
  std::set<std::string> allowed;  // binary public keys, 32 bytes
  std::atomic<int> refused{0};
  std::atomic<bool> stop{false};
  std::thread thread;

  // One request: version, id, domain, address, identity, mechanism, credentials.
  void answer(const std::vector<zmq::message_t>& request) {
    bool ok = false;
    if (request.size() >= 7 && request[5].to_string() == "CURVE") {
      const std::lock_guard<std::mutex> lock(mutex);
      ok = allowed.count(request[6].to_string()) > 0;
    }
    if (!ok) ++refused;
    const std::array<std::string, 6> reply{"1.0",
                                           request.size() > 1 ? request[1].to_string() : "",
                                           ok ? "200" : "400",
                                           ok ? "OK" : "not a key of this run",
                                           "",
                                           ""};
    for (std::size_t i = 0; i < reply.size(); ++i)
      socket.send(zmq::buffer(reply[i]), i + 1 < reply.size() ? zmq::send_flags::sndmore : zmq::send_flags::none);
  }

  void run() {
    zmq::pollitem_t item{static_cast<void*>(socket), 0, ZMQ_POLLIN, 0};
    while (!stop) {
      try {
        if (zmq::poll(&item, 1, std::chrono::milliseconds(50)) == 0) continue;
        std::vector<zmq::message_t> request;
        if (zmq::recv_multipart(socket, std::back_inserter(request))) answer(request);
      } catch (const zmq::error_t& e) {
        if (e.num() != EINTR) throw;  // a signal for the coupler landed in this thread
      }
    }
    socket.close();
  }
};

Gatekeeper::Gatekeeper(zmq::context_t& context) : state_(std::make_unique<State>(context)) {
  state_->thread = std::thread([s = state_.get()] { s->run(); });
}

Gatekeeper::~Gatekeeper() {
  state_->stop = true;
  state_->thread.join();
}

void Gatekeeper::allow(const std::string& public_key) {
  std::array<std::uint8_t, 32> binary{};
  if (public_key.size() != 40 || !zmq_z85_decode(binary.data(), public_key.c_str()))
    throw std::runtime_error("a CURVE public key is 40 characters of Z85");
  const std::lock_guard<std::mutex> lock(state_->mutex);
  state_->allowed.emplace(reinterpret_cast<const char*>(binary.data()), binary.size());
}

void Gatekeeper::admit_child(const KeyPair& coupler, const fs::path& path) {
  const ChildKeys child{coupler.public_key, make_key_pair()};
  allow(child.own.public_key);
  write_child_keys(path, child);
}

int Gatekeeper::refused() const { return state_->refused; }

}  // namespace cfddem::curve
