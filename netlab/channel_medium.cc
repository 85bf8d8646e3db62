// The network lab's shared channel: one process for all the lab's nodes. In each node's
// namespace iptables-legacy's NFQUEUE target hands it every UDP packet the node sends to the
// lab's other nodes (mangle POSTROUTING, queue --queue); it folds the copies of one datagram
// into one frame, runs the nodes' MAC on one Air in the run's simulated time (ChannelMac,
// netlab/channel_mac.h, on common/radio/channel.h) and lets each copy go (NF_ACCEPT) or drops
// it once its frame is settled. Packets to addresses that are not nodes pass at once.
// With --carries user-data only the application's samples (RTPS DATA of a writer that is not
// one of Fast DDS's builtin endpoints: the peer states) go on the channel; discovery,
// liveliness, heartbeats and acknacks pass at once, as if on a channel of their own (the
// software channel carries the peer states alone).
//
//   channel_medium --mac aloha|csma --rate-mbps R --node NETNS=ADDR@X,Y,Z [--node ...]
//                  [--queue N] [--range-m M] [--sense-range-m M] [--preamble-us U]
//                  [--overhead-bytes B] [--latency-us U] [--backoff-us U] [--queue-packets K]
//                  [--speed X] [--min-wall-us U] [--min-frame-bytes B] [--seed S]
//                  [--books-prefix P] [--live-books FILE] [--carries all|user-data]
//                  [--fold-us U] [--rt-priority P] [--positions-stdin]
//
// --rt-priority P (default 10; 0: none): the medium runs SCHED_FIFO at P. It stamps a packet
// when it reads it; a normal process on a machine busy with the team reads late and in batches,
// so frames of different senders look simultaneous (30 agents on 2 cores: 24% of the gaps
// between frame starts under a quarter airtime where Poisson times give 7%, and ALOHA
// delivered 0.43 where the software channel delivers 0.59; at SCHED_FIFO 8% and 0.60). Bounded:
// RLIMIT_RTTIME 0.2 s of CPU without blocking drops it back to normal scheduling (SIGXCPU),
// 1 s kills it; a medium not allowed real time says so on its first line and runs as it can.
//
// --fold-us U (wall time, default 50000): a copy that the kernel hands over at most U after the
// first copy of its frame belongs to that frame even once it has ended (Fast DDS sends a sample
// to its readers one sendto after another: with 30 agents on 2 cores, 29 copies took up to 20 ms,
// far longer than a frame is on the air); its verdict is then what its receiver heard of the frame.
// The log line counts such late copies and the longest spread seen.
//
// Simulated time is the wall time since start times --speed: at --speed X every airtime,
// backoff and latency lasts 1/X of its simulated value in wall time. The medium stamps a
// packet when it reads it and runs its events when its timer wakes it: about 50 us late on
// average here (timer slack 1 ns; the mean it prints at the end), a few ms at worst on a busy
// machine. So a frame of --min-frame-bytes (64) on the air less than --min-wall-us (100 us)
// of wall time is refused at start, one line, exit 2: its timing would be the machine's.
//
// --positions-stdin: the nodes move; each line on stdin is every node's position, in --node
// order, "x y z x y z ..." (scripts/lab_control.py writes one per complete step of the run).
// A malformed line is counted and ignored; the end of stdin (its writer gone) stops the medium.
//
// --books-prefix P: at the end, Pchannel.csv (per node and simulated second: t_s, node,
// transmissions, attempts, airtime_ms, busy_share, defer_ms, queue_max, queue_dropped, and
// delivered and collided: the copies of the frames it started that second) and
// Pchannel_pairs.csv (per ordered pair and simulated second: t_s, src, dst, copies, delivered,
// collided, out_of_range, queue_dropped, airtime_ms: the airtime of the frames that carried
// the pair's copies). At SIGTERM/SIGINT it lets go what it holds, writes its
// books and prints one line: frames, copies, the CPU per copy, and how late it ran its events
// (mean, max).
//
// --live-books FILE: every 0.25 s of wall time, and at the end, FILE is replaced (written
// aside, then renamed) by the running totals per ordered pair of the copies of user data:
// src,dst,copies,delivered,collided,out_of_range,queue_dropped,airtime_ms. The lab's controller
// reads it into network.csv, and a killed run keeps the last.
#include <arpa/inet.h>
#include <fcntl.h>
#include <libnetfilter_queue/libnetfilter_queue.h>
#include <linux/netfilter.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

#include "netlab/tool.h"
#include "radio/channel_mac.h"

namespace {

using wildfire::netlab::g_stop;
double Mono() { return wildfire::netlab::MonotonicSeconds(); }

struct NodeSpec {
  std::string netns;
  uint32_t addr = 0;  // network order
  wildfire::Vec3 p{0, 0, 0};
};

struct Options {
  wildfire::MacOptions mac;
  std::vector<NodeSpec> nodes;
  int queue = 1;
  double speed = 1;
  double fold_wall_s = 50e-3;
  int rt_priority = 10;
  double min_wall_s = 100e-6;
  int min_frame_bytes = 64;
  std::string books;
  std::string live_books;
  bool user_data_only = false;  // --carries user-data
  bool positions_stdin = false;
};

[[noreturn]] void Usage(const std::string& why) {
  std::fprintf(stderr,
               "channel_medium: %s\nusage: channel_medium --mac aloha|csma --rate-mbps R "
               "--node NETNS=ADDR@X,Y,Z [--node ...] [--queue N] [--range-m M] "
               "[--sense-range-m M] [--preamble-us U] [--overhead-bytes B] [--latency-us U] "
               "[--backoff-us U] [--queue-packets K] [--speed X] [--min-wall-us U] "
               "[--min-frame-bytes B] [--seed S] "
               "[--books-prefix P] [--live-books FILE] [--carries all|user-data] "
               "[--fold-us U] [--rt-priority P] [--positions-stdin]\n",
               why.c_str());
  std::exit(2);
}

double Number(const std::string& flag, const char* v, double lo, double hi) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(v, &end);
  if (errno || end == v || *end || !(x >= lo && x <= hi))
    Usage(flag + " = " + v + ": must be a number in [" + std::to_string(lo) + ", " +
          std::to_string(hi) + "]");
  return x;
}

NodeSpec ParseNode(const std::string& v) {
  const size_t eq = v.find('='), at = v.find('@');
  if (eq == std::string::npos || at == std::string::npos || at < eq || eq == 0)
    Usage("--node " + v + ": must be NETNS=ADDR@X,Y,Z");
  NodeSpec n;
  n.netns = v.substr(0, eq);
  const std::string addr = v.substr(eq + 1, at - eq - 1);
  in_addr a{};
  if (inet_pton(AF_INET, addr.c_str(), &a) != 1) Usage("--node " + v + ": bad address " + addr);
  n.addr = a.s_addr;
  double xyz[3];
  if (std::sscanf(v.c_str() + at + 1, "%lf,%lf,%lf", &xyz[0], &xyz[1], &xyz[2]) != 3)
    Usage("--node " + v + ": bad position (X,Y,Z in metres)");
  n.p = wildfire::Vec3(xyz[0], xyz[1], xyz[2]);
  return n;
}

Options ParseFlags(int argc, char** argv) {
  Options o;
  wildfire::ChannelParams& p = o.mac.params;
  bool have_mac = false, have_rate = false;
  for (int i = 1; i < argc; i += 2) {
    const std::string f = argv[i];
    if (i + 1 >= argc && f != "--positions-stdin") Usage(f + " needs a value");
    const char* v = argv[i + 1];
    if (f == "--mac") {
      try {
        p.mac = wildfire::MacFromName(v);
      } catch (const std::exception& e) {
        Usage(std::string("--mac: ") + e.what());
      }
      have_mac = true;
    } else if (f == "--rate-mbps") {
      p.rate_mbps = Number(f, v, 1e-6, 1e6), have_rate = true;
    } else if (f == "--node") {
      o.nodes.push_back(ParseNode(v));
    } else if (f == "--queue") {
      o.queue = static_cast<int>(Number(f, v, 0, 65535));
    } else if (f == "--range-m") {
      p.range_m = Number(f, v, 0, 1e9);
    } else if (f == "--sense-range-m") {
      p.sense_range_m = Number(f, v, 0, 1e9);
    } else if (f == "--preamble-us") {
      p.preamble_s = Number(f, v, 0, 1e9) * 1e-6;
    } else if (f == "--overhead-bytes") {
      p.overhead_bytes = Number(f, v, 0, 1e6);
    } else if (f == "--latency-us") {
      p.latency_s = Number(f, v, 0, 1e9) * 1e-6;
    } else if (f == "--backoff-us") {
      p.backoff_mean_s = Number(f, v, 1e-3, 1e9) * 1e-6;
    } else if (f == "--queue-packets") {
      o.mac.queue_packets = static_cast<int>(Number(f, v, 1, 1e6));
    } else if (f == "--speed") {
      o.speed = Number(f, v, 1e-6, 1e6);
    } else if (f == "--min-wall-us") {
      o.min_wall_s = Number(f, v, 0, 1e9) * 1e-6;
    } else if (f == "--min-frame-bytes") {
      o.min_frame_bytes = static_cast<int>(Number(f, v, 1, 65535));
    } else if (f == "--seed") {
      o.mac.seed = static_cast<uint64_t>(Number(f, v, 0, 1e15));
    } else if (f == "--books-prefix") {
      o.books = v;
    } else if (f == "--rt-priority") {
      o.rt_priority = static_cast<int>(Number(f, v, 0, 99));
    } else if (f == "--fold-us") {
      o.fold_wall_s = Number(f, v, 0, 1e6) * 1e-6;
    } else if (f == "--live-books") {
      o.live_books = v;
    } else if (f == "--carries") {
      const std::string c = v;
      if (c != "all" && c != "user-data") Usage("--carries " + c + ": must be all or user-data");
      o.user_data_only = c == "user-data";
    } else if (f == "--positions-stdin") {
      o.positions_stdin = true;
      --i;  // a switch: no value
    } else {
      Usage("unknown flag " + f);
    }
  }
  if (!have_mac) Usage("--mac is required");
  if (!have_rate) Usage("--rate-mbps is required");
  o.mac.fold_s = o.fold_wall_s * o.speed;
  if (o.nodes.size() < 2) Usage("at least two --node are needed");
  return o;
}

struct Queue {
  nfq_handle* h = nullptr;
  nfq_q_handle* q = nullptr;
  int node = 0;
};

struct Medium {
  Options o;
  std::vector<Queue> queues;
  std::unordered_map<uint32_t, int> node_of;  // address (network order) -> node
  std::unique_ptr<wildfire::ChannelMac> mac;
  double t0 = 0;
  long copies = 0, passed = 0, off_channel = 0;
  // Set once it stops: what the kernel still hands it (while a queue is unbound, its last
  // messages are read and dispatched) passes at once, on the queue it came from.
  bool closing = false;
  double late_sum = 0, late_max = 0;
  long late_n = 0;
  long moves = 0, bad_moves = 0;
  std::string stdin_rest;

  double SimNow() const { return (Mono() - t0) * o.speed; }
};

Medium* g_medium = nullptr;

int OnPacket(nfq_q_handle* q, nfgenmsg*, nfq_data* nfa, void* data) {
  Medium& m = *g_medium;
  const int src = *static_cast<int*>(data);
  const nfqnl_msg_packet_hdr* ph = nfq_get_msg_packet_hdr(nfa);
  if (!ph) return 0;
  const uint32_t id = ntohl(ph->packet_id);
  if (m.closing) {
    ++m.passed;
    return nfq_set_verdict(q, id, NF_ACCEPT, 0, nullptr);
  }
  unsigned char* pkt = nullptr;
  const int len = nfq_get_payload(nfa, &pkt);
  // IPv4, UDP, to a node: on the channel; anything else passes (and so does a runt).
  const int ihl = len >= 20 ? 4 * (pkt[0] & 0x0f) : 0;
  if (len < 20 || (pkt[0] >> 4) != 4 || pkt[9] != 17 || ihl < 20 || len < ihl + 8) {
    ++m.passed;
    return nfq_set_verdict(q, id, NF_ACCEPT, 0, nullptr);
  }
  uint32_t dst_addr;
  std::memcpy(&dst_addr, pkt + 16, 4);
  const auto it = m.node_of.find(dst_addr);
  if (it == m.node_of.end() || it->second == src) {
    ++m.passed;
    return nfq_set_verdict(q, id, NF_ACCEPT, 0, nullptr);
  }
  unsigned carried = wildfire::kNoData;
  const uint64_t key = wildfire::FoldKey(pkt + ihl + 8, len - ihl - 8, &carried);
  if (m.o.user_data_only && !(carried & wildfire::kUserData)) {
    ++m.passed, ++m.off_channel;
    return nfq_set_verdict(q, id, NF_ACCEPT, 0, nullptr);
  }
  ++m.copies;
  m.mac->Arrive(m.SimNow(), src, it->second, id, key, len, carried);
  return 0;
}

// Opens the node's queue inside its namespace (the socket keeps it after we return).
bool OpenQueue(Medium& m, int node, int home) {
  const std::string path = "/run/netns/" + m.o.nodes[static_cast<size_t>(node)].netns;
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || setns(fd, CLONE_NEWNET) != 0) {
    std::fprintf(stderr, "channel_medium: cannot enter %s: %s\n", path.c_str(),
                 std::strerror(errno));
    if (fd >= 0) close(fd);
    return false;
  }
  close(fd);
  Queue& q = m.queues[static_cast<size_t>(node)];
  q.node = node;
  q.h = nfq_open();
  bool ok = q.h != nullptr;
  if (ok) {
    nfq_bind_pf(q.h, AF_INET);
    q.q = nfq_create_queue(q.h, static_cast<uint16_t>(m.o.queue), &OnPacket, &q.node);
    ok = q.q != nullptr;
  }
  if (ok) {
    nfq_set_mode(q.q, NFQNL_COPY_PACKET, 0xffff);
    nfq_set_queue_maxlen(q.q, 65536);
    nfnl_rcvbufsiz(nfq_nfnlh(q.h), 8 << 20);
  } else {
    std::fprintf(stderr, "channel_medium: cannot bind queue %d in %s: %s\n", m.o.queue,
                 path.c_str(), std::strerror(errno));
  }
  if (setns(home, CLONE_NEWNET) != 0) {
    std::fprintf(stderr, "channel_medium: cannot return home: %s\n", std::strerror(errno));
    return false;
  }
  return ok;
}

// The positions on stdin: every complete line moves every node (at the time it is read).
void ReadPositions(Medium& m, pollfd& in) {
  char buf[65536];
  const ssize_t n = read(0, buf, sizeof buf);
  if (n <= 0) {
    // EOF: whoever fed the positions (the lab's controller) is gone; so is the run.
    in.fd = -1;
    g_stop = 1;
    return;
  }
  m.stdin_rest.append(buf, static_cast<size_t>(n));
  for (size_t nl; (nl = m.stdin_rest.find('\n')) != std::string::npos;) {
    const std::string line = m.stdin_rest.substr(0, nl);
    m.stdin_rest.erase(0, nl + 1);
    std::vector<double> v;
    const char* c = line.c_str();
    for (char* end = nullptr;; c = end) {
      const double x = std::strtod(c, &end);
      if (end == c) break;
      v.push_back(x);
    }
    const size_t nodes = m.o.nodes.size();
    bool finite = true;
    for (double x : v) finite = finite && std::isfinite(x);
    if (v.size() != 3 * nodes || !finite || *c != '\0') {
      ++m.bad_moves;
      continue;
    }
    m.mac->Advance(m.SimNow());
    for (size_t i = 0; i < nodes; ++i)
      m.mac->Move(static_cast<int>(i), wildfire::Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]));
    ++m.moves;
  }
  if (m.stdin_rest.size() > (1 << 20)) m.stdin_rest.clear(), ++m.bad_moves;
}

// The running totals of the user data's copies per pair (--live-books), replaced whole.
void WriteLiveBooks(const Medium& m) {
  if (m.o.live_books.empty()) return;
  const std::string aside = m.o.live_books + ".part";
  FILE* f = std::fopen(aside.c_str(), "w");
  if (!f) return;
  std::fprintf(f, "src,dst,copies,delivered,collided,out_of_range,queue_dropped,airtime_ms\n");
  for (const auto& [pair, b] : m.mac->user_pair_books())
    std::fprintf(f, "%d,%d,%ld,%ld,%ld,%ld,%ld,%.3f\n", pair.first, pair.second, b.copies,
                 b.delivered, b.collided, b.out_of_range, b.queue_dropped, 1e3 * b.airtime_s);
  if (std::fclose(f) == 0) std::rename(aside.c_str(), m.o.live_books.c_str());
}

void Serve(Medium& m) {
  std::vector<pollfd> fds;
  for (const Queue& q : m.queues) fds.push_back({nfq_fd(q.h), POLLIN, 0});
  const size_t queues = fds.size();
  if (m.o.positions_stdin) fds.push_back({0, POLLIN, 0});
  alignas(8) static char buf[1 << 17];
  constexpr double kLiveEvery = 0.25;  // wall seconds between two live books
  double next_live = Mono() + kLiveEvery;
  while (!g_stop) {
    if (Mono() >= next_live) WriteLiveBooks(m), next_live = Mono() + kLiveEvery;
    const double next = m.mac->NextEvent();
    const double now = m.SimNow();
    timespec ts{0, 200'000'000};
    if (next <= now) {
      ts = {0, 0};
    } else if (std::isfinite(next) && (next - now) / m.o.speed < 0.2) {
      const double wall = (next - now) / m.o.speed;
      ts = {0, static_cast<long>(wall * 1e9)};
    }
    const int r = ppoll(fds.data(), fds.size(), &ts, nullptr);
    if (r < 0 && errno != EINTR) break;
    // What was due before anything new is read, then what arrived (stamped as read).
    const double t1 = m.SimNow();
    if (next <= t1) {
      const double late = (t1 - next) / m.o.speed;
      m.late_sum += late, ++m.late_n;
      if (late > m.late_max) m.late_max = late;
    }
    m.mac->Advance(t1);
    if (r > 0) {
      if (fds.size() > queues && (fds[queues].revents & (POLLIN | POLLHUP)))
        ReadPositions(m, fds[queues]);
      for (size_t i = 0; i < queues; ++i) {
        if (!(fds[i].revents & POLLIN)) continue;
        for (int k = 0; k < 256; ++k) {  // drain what is there, bounded
          const ssize_t n = recv(fds[i].fd, buf, sizeof buf, MSG_DONTWAIT);
          if (n <= 0) break;
          nfq_handle_packet(m.queues[i].h, buf, static_cast<int>(n));
        }
      }
    }
    m.mac->Advance(m.SimNow());
  }
  m.closing = true;
  m.mac->Flush();
}

void WriteBooks(const Medium& m) {
  if (m.o.books.empty()) return;
  FILE* f = std::fopen((m.o.books + "channel.csv").c_str(), "w");
  if (f) {
    std::fprintf(
        f,
        "t_s,node,transmissions,attempts,airtime_ms,busy_share,defer_ms,queue_max,queue_dropped,"
        "delivered,collided\n");
    const auto& books = m.mac->node_books();
    for (size_t i = 0; i < books.size(); ++i)
      for (const auto& [sec, b] : books[i])
        std::fprintf(f, "%ld,%zu,%ld,%ld,%.3f,%.4f,%.3f,%d,%ld,%ld,%ld\n", sec, i, b.transmissions,
                     b.attempts, 1e3 * b.airtime_s, std::min(1.0, b.busy_s), 1e3 * b.defer_s,
                     b.queue_max, b.queue_dropped, b.delivered, b.collided);
    std::fclose(f);
  }
  f = std::fopen((m.o.books + "channel_pairs.csv").c_str(), "w");
  if (f) {
    std::fprintf(f,
                 "t_s,src,dst,copies,delivered,collided,out_of_range,queue_dropped,airtime_ms\n");
    for (const auto& [key, b] : m.mac->pair_seconds())
      std::fprintf(f, "%ld,%d,%d,%ld,%ld,%ld,%ld,%ld,%.3f\n", std::get<2>(key), std::get<0>(key),
                   std::get<1>(key), b.copies, b.delivered, b.collided, b.out_of_range,
                   b.queue_dropped, 1e3 * b.airtime_s);
    std::fclose(f);
  }
}

void PrintBooks(const Medium& m) {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const double cpu =
      ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + 1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  long delivered = 0, collided = 0, out = 0, dropped = 0;
  for (const auto& [pair, b] : m.mac->pair_books())
    delivered += b.delivered, collided += b.collided, out += b.out_of_range,
        dropped += b.queue_dropped;
  std::printf(
      "channel_medium: %ld frames (%ld of RTPS data, %.0f bytes on average), %ld copies (%ld "
      "delivered, %ld collided, %ld "
      "out of range, "
      "%ld queue dropped, %ld released at stop; %ld late, spread up to %.2f ms), %ld passed (%ld "
      "off the channel), %.1f us of CPU "
      "a copy, events late by %.3f ms mean %.3f ms max, %ld moves (%ld malformed)\n",
      m.mac->frames(), m.mac->data_frames(),
      m.mac->data_frames() ? static_cast<double>(m.mac->data_bytes()) / m.mac->data_frames() : 0.0,
      m.copies, delivered, collided, out, dropped, m.mac->flushed(), m.mac->late_copies(),
      1e3 * m.mac->max_spread_s() / m.o.speed, m.passed, m.off_channel,
      m.copies ? 1e6 * cpu / static_cast<double>(m.copies) : 0.0,
      m.late_n ? 1e3 * m.late_sum / static_cast<double>(m.late_n) : 0.0, 1e3 * m.late_max, m.moves,
      m.bad_moves);
}

// SCHED_FIFO at `priority`, bounded by RLIMIT_RTTIME (above). Returns what it runs at, for the
// first line.
std::string RealTime(int priority) {
  if (priority <= 0) return "normal scheduling";
  const rlimit bound{200'000, 1'000'000};  // us of CPU without a blocking call: soft, hard
  if (setrlimit(RLIMIT_RTTIME, &bound) != 0)
    return std::string("normal scheduling (no RLIMIT_RTTIME: ") + std::strerror(errno) + ")";
  signal(SIGXCPU, [](int) {
    const sched_param normal{0};
    sched_setscheduler(0, SCHED_OTHER, &normal);  // a plain system call
  });
  const sched_param fifo{priority};
  if (sched_setscheduler(0, SCHED_FIFO | SCHED_RESET_ON_FORK, &fifo) != 0)
    return std::string("normal scheduling (SCHED_FIFO refused: ") + std::strerror(errno) + ")";
  return "SCHED_FIFO " + std::to_string(priority);
}

}  // namespace

int main(int argc, char** argv) {
  Medium m;
  m.o = ParseFlags(argc, argv);
  g_medium = &m;
  std::vector<wildfire::Vec3> pos;
  for (size_t i = 0; i < m.o.nodes.size(); ++i) {
    if (!m.node_of.emplace(m.o.nodes[i].addr, static_cast<int>(i)).second)
      Usage("two --node with the same address");
    pos.push_back(m.o.nodes[i].p);
  }
  auto verdict = [&m](int node, uint32_t packet, bool accept) {
    nfq_set_verdict(m.queues[static_cast<size_t>(node)].q, packet, accept ? NF_ACCEPT : NF_DROP, 0,
                    nullptr);
  };
  m.mac = std::make_unique<wildfire::ChannelMac>(m.o.mac, pos, verdict);
  const double wall_air = m.mac->Airtime(m.o.min_frame_bytes) / m.o.speed;
  if (wall_air < m.o.min_wall_s) {
    std::fprintf(stderr,
                 "channel_medium: at --speed %g a %d-byte frame is on the air %.1f us of wall "
                 "time, below the medium's resolution of %.0f us: lower the speed or the rate\n",
                 m.o.speed, m.o.min_frame_bytes, 1e6 * wall_air, 1e6 * m.o.min_wall_s);
    return 2;
  }
  m.queues.resize(m.o.nodes.size());
  const int home = open("/proc/self/ns/net", O_RDONLY | O_CLOEXEC);
  for (size_t i = 0; i < m.o.nodes.size(); ++i)
    if (home < 0 || !OpenQueue(m, static_cast<int>(i), home)) return 1;
  close(home);
  wildfire::netlab::StopOnSignals();
  prctl(PR_SET_TIMERSLACK, 1UL);  // its timers to the microsecond, not the default 50 us
  const std::string scheduling = RealTime(m.o.rt_priority);
  m.t0 = Mono();
  std::printf("channel_medium: queue %d in %zu namespaces, %s at %g Mbit/s, speed %g, %s\n",
              m.o.queue, m.o.nodes.size(),
              m.o.mac.params.mac == wildfire::Mac::kCsma ? "csma" : "aloha",
              m.o.mac.params.rate_mbps, m.o.speed, scheduling.c_str());
  std::fflush(stdout);
  Serve(m);
  WriteBooks(m);
  WriteLiveBooks(m);
  PrintBooks(m);
  for (Queue& q : m.queues) {
    nfq_destroy_queue(q.q);
    nfq_close(q.h);
  }
  return 0;
}
