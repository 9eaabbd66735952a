// The cost of one coupling exchange against a plain memcpy of the same bytes.
//
// Two real processes stand in for dem_proc and the fluid process and do exactly their
// share of an exchange, with no physics: on `advance` the DEM peer writes radius,
// type, position and velocity of N particles into the segment (slot = tag - 1) and the
// fluid peer reads them and writes force, drag coefficient and fluid velocity. The
// coupler side times the two request/reply round trips, for each transport: shared
// memory (ZeroMQ over ipc for the commands), TCP on loopback with the arrays in the
// messages in the clear, and the same encrypted with CURVE (the TCP transport's own).
//   bench_exchange [--particles 10000,50000] [--repeats 2000] [--transports shm,tcp,curve]
#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <memory>
#include <numeric>
#include <optional>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>
#include <zmq.hpp>

#include "cfddem/wire/channel.hpp"
#include "cfddem/wire/segment.hpp"
#include "child_process.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
namespace protocol = cfddem::protocol;

namespace {

// What each peer owns locally, as LIGGGHTS and the fluid solver would.
struct LocalParticles {
  explicit LocalParticles(std::size_t n) : radius(n, 0.001), x(3 * n, 0.01), v(3 * n, 0.1), type(n, 1) {}
  std::vector<double> radius, x, v;
  std::vector<int> type;
};

void dem_share(cfddem::Segment& seg, const LocalParticles& p) {
  const auto& s = seg.slots();
  const std::size_t n = p.radius.size();
  std::memset(s.alive, 0, seg.capacity());
  for (std::size_t k = 0; k < n; ++k) {
    s.alive[k] = 1;
    s.type[k] = p.type[k];
    s.radius[k] = p.radius[k];
    for (int a = 0; a < 3; ++a) {
      s.position[3 * k + a] = p.x[3 * k + a];
      s.velocity[3 * k + a] = p.v[3 * k + a];
    }
  }
  seg.header().live_count = n;
}

void fluid_share(cfddem::Segment& seg, LocalParticles& p) {
  const auto& s = seg.slots();
  for (std::size_t k = 0; k < seg.capacity(); ++k) {
    if (!s.alive[k]) continue;
    p.radius[k] = s.radius[k];
    for (int a = 0; a < 3; ++a) {
      p.x[3 * k + a] = s.position[3 * k + a];
      p.v[3 * k + a] = s.velocity[3 * k + a];
      s.force_explicit[3 * k + a] = 1e-5 * p.v[3 * k + a];
      s.fluid_velocity[3 * k + a] = 0.5 * p.v[3 * k + a];
    }
    s.drag_coefficient[k] = 1e-4 * p.radius[k];
  }
}

protocol::Role role_of(const std::string& peer) { return peer == "dem" ? protocol::Role::Dem : protocol::Role::Fluid; }

// `segment_name` empty: TCP, with a segment of `capacity` of the peer's own.
int serve_peer(const std::string& role, const std::string& segment_name, std::size_t capacity,
               const std::string& endpoint, const std::string& keys) {
  const bool tcp = segment_name.empty();
  cfddem::Segment seg = tcp ? cfddem::Segment::create_private(capacity) : cfddem::Segment::attach(segment_name);
  LocalParticles local(seg.capacity());
  zmq::context_t ctx;
  const auto child_keys = keys.empty() ? std::nullopt : std::optional(cfddem::curve::read_child_keys(keys));
  cfddem::Server server(ctx, endpoint, role_of(role), tcp ? &seg : nullptr, child_keys ? &*child_keys : nullptr);
  server.serve([&](const protocol::Request& r) {
    if (r.command == protocol::Command::Advance) {
      if (role == "dem") dem_share(seg, local);
      else fluid_share(seg, local);
    }
    return protocol::Reply{};
  });
  return 0;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The coupler's side of one transport: its segment, its channels and the two peers.
struct Coupled {
  Coupled(const std::string& transport, std::size_t particles, const fs::path& self)
      : name(fmt::format("cfddem-bench-{}-{}", ::getpid(), particles)),
        guard(name),
        seg(transport == "shm" ? cfddem::Segment::create(name, particles) : cfddem::Segment::create_private(particles)) {
    const bool tcp = transport != "shm", curve = transport == "curve";
    if (curve) gatekeeper = std::make_unique<cfddem::curve::Gatekeeper>(ctx);
    for (const char* role : {"dem", "fluid"}) {
      const std::string bind = tcp ? "tcp://127.0.0.1:*" : fmt::format("ipc://{}/{}-{}.ipc", dir.string(), name, role);
      clients.push_back(std::make_unique<cfddem::Client>(ctx, role, bind, role_of(role), tcp ? &seg : nullptr,
                                                         curve ? &keys : nullptr));
      std::vector<std::string> args{"--peer", role, "--endpoint", clients.back()->endpoint()};
      if (tcp)
        args.insert(args.end(), {"--capacity", std::to_string(particles)});
      else
        args.insert(args.end(), {"--segment", name});
      if (curve) {
        const fs::path file = dir / fmt::format("{}-{}.keys", name, role);
        gatekeeper->admit_child(keys, file);
        args.insert(args.end(), {"--keys", file.string()});
        key_files.push_back(file);
      }
      peers.push_back(std::make_unique<cfddem::ChildProcess>(role, self, args, dir / fmt::format("{}-{}.log", name, role)));
    }
  }
  ~Coupled() {
    for (const auto& f : key_files) fs::remove(f);
  }

  const fs::path dir = fs::temp_directory_path();
  std::string name;
  cfddem::SegmentGuard guard;
  cfddem::Segment seg;
  zmq::context_t ctx;
  cfddem::curve::KeyPair keys = cfddem::curve::make_key_pair();
  std::unique_ptr<cfddem::curve::Gatekeeper> gatekeeper;
  std::vector<std::unique_ptr<cfddem::Client>> clients;
  std::vector<std::unique_ptr<cfddem::ChildProcess>> peers;
  std::vector<fs::path> key_files;
};

void measure(const std::string& transport, std::size_t particles, int repeats, const fs::path& self) {
  Coupled coupled(transport, particles, self);
  cfddem::Client &dem = *coupled.clients[0], &fluid = *coupled.clients[1];
  cfddem::ChildProcess &dem_proc = *coupled.peers[0], &fluid_proc = *coupled.peers[1];
  const auto alive = [&] { dem_proc.check_alive(); fluid_proc.check_alive(); };
  const auto timeout = std::chrono::seconds(30);

  std::vector<double> exchange, sync;
  for (int i = 0; i < repeats + repeats / 10; ++i) {
    auto t0 = Clock::now();
    dem.call(protocol::Request::advance(1, 1e-5), timeout, alive);
    fluid.call(protocol::Request::advance(1, 1e-5), timeout, alive);
    auto t1 = Clock::now();
    dem.call(protocol::Request::read_state(), timeout, alive);
    fluid.call(protocol::Request::read_state(), timeout, alive);
    auto t2 = Clock::now();
    if (i < repeats / 10) continue;  // warm-up
    exchange.push_back(std::chrono::duration<double>(t1 - t0).count());
    sync.push_back(std::chrono::duration<double>(t2 - t1).count());
  }
  dem.call(protocol::Request::shutdown(), timeout, alive);
  fluid.call(protocol::Request::shutdown(), timeout, alive);
  dem_proc.stop(5);
  fluid_proc.stop(5);

  // The same bytes by memcpy: state one way (radius, type, alive, position, velocity),
  // forces the other (force, drag coefficient, fluid velocity).
  const std::size_t bytes = particles * (8 * (1 + 3 + 3) + 4 + 1) + particles * 8 * (3 + 1 + 3);
  std::vector<char> from(bytes, 1), to(bytes, 0);
  std::vector<double> copies;
  for (int i = 0; i < repeats; ++i) {
    auto t0 = Clock::now();
    std::memcpy(to.data(), from.data(), bytes);
    copies.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    from[i % bytes] = static_cast<char>(i);
  }
  const double e = median(exchange), s = median(sync), m = median(copies);
  fmt::print("{:>9} {:>9} {:>9.2f} MB {:>12.1f} us {:>14.1f} us {:>12.1f} us {:>8.1f}\n", transport, particles,
             bytes / 1e6, e * 1e6, s * 1e6, m * 1e6, e / m);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cost of one coupling exchange"};
  std::vector<std::size_t> counts{10000, 50000};
  int repeats = 2000;
  std::vector<std::string> transports{"shm", "tcp", "curve"};
  std::string peer, segment, endpoint, keys;
  std::size_t capacity = 0;
  app.add_option("--particles", counts, "particle counts")->delimiter(',');
  app.add_option("--repeats", repeats, "exchanges per count");
  app.add_option("--transports", transports, "shm, tcp (in the clear), curve (encrypted)")
      ->delimiter(',')
      ->check(CLI::IsMember({"shm", "tcp", "curve"}));
  app.add_option("--peer", peer, "internal: run as the dem or fluid peer");
  app.add_option("--segment", segment, "internal");
  app.add_option("--capacity", capacity, "internal");
  app.add_option("--endpoint", endpoint, "internal");
  app.add_option("--keys", keys, "internal");
  CLI11_PARSE(app, argc, argv);
  if (!peer.empty()) return serve_peer(peer, segment, capacity, endpoint, keys);

  const fs::path self = fs::canonical("/proc/self/exe");
  fmt::print("median of {} exchanges (two request/reply round trips with the particle copies in\n"
             "the peers), of the round trips alone, and of a memcpy of the same bytes\n\n", repeats);
  fmt::print("{:>9} {:>9} {:>12} {:>15} {:>17} {:>15} {:>8}\n", "transport", "particles", "bytes", "exchange",
             "round trips only", "memcpy", "ratio");
  // Side by side in one run, each count through every transport in turn.
  for (auto n : counts)
    for (const auto& t : transports) measure(t, n, repeats, self);
  return 0;
}
