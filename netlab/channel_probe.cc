// A lab tool for checking the channel without DDS: a sender of fixed-size UDP datagrams at the
// times of a Poisson process, and a sink that counts what arrives.
//
//   channel_probe send --to ADDR[,ADDR...] --port P --bytes B --rate PER_S --seconds S
//                      [--seed N] [--id I]
//   channel_probe sink --port P --seconds S
//
// send: each datagram goes to every --to address (the copies of one frame, byte for byte the
// same: id, sequence number, zeros to B bytes); prints "channel_probe: sent N".
// sink: counts the datagrams it receives until SIGTERM (or S seconds), then what is still in
// its socket; prints "channel_probe: received N".
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "netlab/tool.h"

namespace {

using wildfire::netlab::g_stop;
double Mono() { return wildfire::netlab::MonotonicSeconds(); }

[[noreturn]] void Usage(const std::string& why) {
  std::fprintf(stderr,
               "channel_probe: %s\nusage: channel_probe send --to ADDR[,ADDR...] --port P "
               "--bytes B --rate PER_S --seconds S [--seed N] [--id I]\n"
               "       channel_probe sink --port P --seconds S\n",
               why.c_str());
  std::exit(2);
}

double Number(const std::string& flag, const std::string& v, double lo, double hi) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(v.c_str(), &end);
  if (errno || end == v.c_str() || *end || !(x >= lo && x <= hi))
    Usage(flag + " = " + v + ": must be a number in [" + std::to_string(lo) + ", " +
          std::to_string(hi) + "]");
  return x;
}

struct Flags {
  std::vector<sockaddr_in> to;
  int port = 0, bytes = 100;
  double rate = 0, seconds = 0;
  uint32_t seed = 1, id = 0;
};

Flags Parse(int argc, char** argv) {
  Flags f;
  for (int i = 2; i < argc; i += 2) {
    const std::string k = argv[i];
    if (i + 1 >= argc) Usage(k + " needs a value");
    const std::string v = argv[i + 1];
    if (k == "--to") {
      size_t from = 0;
      while (from <= v.size()) {
        const size_t comma = std::min(v.find(',', from), v.size());
        sockaddr_in a{};
        a.sin_family = AF_INET;
        if (inet_pton(AF_INET, v.substr(from, comma - from).c_str(), &a.sin_addr) != 1)
          Usage("--to " + v + ": bad address");
        f.to.push_back(a);
        from = comma + 1;
      }
    } else if (k == "--port") {
      f.port = static_cast<int>(Number(k, v, 1, 65535));
    } else if (k == "--bytes") {
      f.bytes = static_cast<int>(Number(k, v, 8, 60000));
    } else if (k == "--rate") {
      f.rate = Number(k, v, 1e-3, 1e6);
    } else if (k == "--seconds") {
      f.seconds = Number(k, v, 0.01, 3600);
    } else if (k == "--seed") {
      f.seed = static_cast<uint32_t>(Number(k, v, 0, 4e9));
    } else if (k == "--id") {
      f.id = static_cast<uint32_t>(Number(k, v, 0, 4e9));
    } else {
      Usage("unknown flag " + k);
    }
  }
  if (!f.port) Usage("--port is required");
  if (!(f.seconds > 0)) Usage("--seconds is required");
  return f;
}

void SleepUntil(double t) {
  const double dt = t - Mono();
  if (dt <= 0) return;
  timespec ts{static_cast<time_t>(dt), static_cast<long>((dt - std::floor(dt)) * 1e9)};
  nanosleep(&ts, nullptr);
}

int Send(const Flags& f) {
  if (f.to.empty() || !(f.rate > 0)) Usage("send needs --to and --rate");
  const int s = socket(AF_INET, SOCK_DGRAM, 0);
  if (s < 0) return std::perror("channel_probe: socket"), 1;
  std::mt19937_64 rng(f.seed);
  std::exponential_distribution<double> gap(f.rate);
  std::vector<unsigned char> buf(static_cast<size_t>(f.bytes), 0);
  const double t0 = Mono();
  uint32_t seq = 0;
  for (double t = t0 + gap(rng); t < t0 + f.seconds; t += gap(rng)) {
    SleepUntil(t);
    ++seq;
    std::memcpy(buf.data(), &f.id, 4);
    std::memcpy(buf.data() + 4, &seq, 4);
    for (sockaddr_in a : f.to) {
      a.sin_port = htons(static_cast<uint16_t>(f.port));
      sendto(s, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
    }
  }
  std::printf("channel_probe: sent %u\n", seq);
  close(s);
  return 0;
}

int Sink(const Flags& f) {
  const int s = socket(AF_INET, SOCK_DGRAM, 0);
  if (s < 0) return std::perror("channel_probe: socket"), 1;
  int rcvbuf = 8 << 20;
  setsockopt(s, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(f.port));
  if (bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
    return std::perror("channel_probe: bind"), 1;
  wildfire::netlab::StopOnSignals();
  std::printf("channel_probe: listening\n");
  std::fflush(stdout);
  long got = 0;
  const double end = Mono() + f.seconds;
  char buf[65536];
  for (double now = Mono(); now < end && !g_stop; now = Mono()) {
    pollfd p{s, POLLIN, 0};
    if (poll(&p, 1, std::min(100, static_cast<int>(std::ceil((end - now) * 1000)))) <= 0) continue;
    while (recv(s, buf, sizeof buf, MSG_DONTWAIT) > 0) ++got;
  }
  while (recv(s, buf, sizeof buf, MSG_DONTWAIT) > 0) ++got;
  std::printf("channel_probe: received %ld\n", got);
  close(s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) Usage("send or sink?");
  const std::string mode = argv[1];
  const Flags f = Parse(argc, argv);
  if (mode == "send") return Send(f);
  if (mode == "sink") return Sink(f);
  Usage("unknown mode " + mode);
}
