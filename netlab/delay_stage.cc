// The network lab's delay stage: a userspace hold on the packet path, for
// kernels without tc netem (this one). iptables-legacy's NFQUEUE target hands
// every packet a node sends into the lab's scope to this process (one per
// node's namespace); it holds each for delay_ms plus a uniform jitter in
// [-jitter_ms, +jitter_ms] and then lets it go (NF_ACCEPT), in arrival order
// per destination: a packet is never released before one queued ahead of it
// to the same address, so no link reorders, and a packet that arrives hard
// behind a later-drawn one to the same address waits for it (the books below
// show what that did to the mean). Packets to different addresses (a state
// sent to nine peers back to back) are delayed independently.
//
//   delay_stage --queue N --delay-ms D [--jitter-ms J] [--seed S] [--max-held K]
//               [--books FILE]
//
// --books: every second, a line per destination it released packets to in that
// second: "monotonic_s,dst,packets,delay_ms_mean" (CLOCK_MONOTONIC, the clock
// scripts/lab_radio.py samples the bridge's counters on; it joins the two).
//
// At SIGTERM/SIGINT it releases what it holds and prints one line of books:
// packets, mean and max delay applied, packets dropped for a full hold, and
// the CPU it spent per packet.
#include <arpa/inet.h>
#include <libnetfilter_queue/libnetfilter_queue.h>
#include <linux/netfilter.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "netlab/delay_hold.h"
#include "netlab/tool.h"

namespace {

using wildfire::netlab::g_stop;
double Now() { return wildfire::netlab::MonotonicSeconds(); }

// The stage: the hold (netlab/delay_hold.h) on the kernel's queue, and its books.
struct Stage {
  nfq_q_handle* q = nullptr;
  wildfire::netlab::DelayHold::Options options;
  std::unique_ptr<wildfire::netlab::DelayHold> hold;
  uint64_t packets = 0;
  double delay_sum = 0, delay_max = 0;
  double scheduled_sum = 0, scheduled_sq = 0;  // what the draws asked for
  // --books: this second's packets and delay sum by destination.
  FILE* books = nullptr;
  double next_books = 0;
  std::unordered_map<uint32_t, std::pair<uint64_t, double>> second;
};

void WriteBooks(Stage& st, double now) {
  for (const auto& [dst, c] : st.second) {
    char addr[INET_ADDRSTRLEN];
    inet_ntop(AF_INET, &dst, addr, sizeof addr);
    std::fprintf(st.books, "%.3f,%s,%llu,%.3f\n", now, addr,
                 static_cast<unsigned long long>(c.first), 1e3 * c.second / c.first);
  }
  std::fflush(st.books);
  st.second.clear();
}

int OnPacket(nfq_q_handle* q, nfgenmsg*, nfq_data* nfa, void* data) {
  Stage& st = *static_cast<Stage*>(data);
  const nfqnl_msg_packet_hdr* ph = nfq_get_msg_packet_hdr(nfa);
  if (!ph) return 0;
  const uint32_t id = ntohl(ph->packet_id);
  unsigned char* pkt = nullptr;
  const int len = nfq_get_payload(nfa, &pkt);
  if (!st.hold->Arrive(id, pkt, len, Now())) return nfq_set_verdict(q, id, NF_DROP, 0, nullptr);
  return 0;
}

void ReleaseDue(Stage& st, double now, bool all) {
  st.hold->Release(now, all, [&st](uint32_t id, uint32_t dst, double d, double scheduled) {
    nfq_set_verdict(st.q, id, NF_ACCEPT, 0, nullptr);
    ++st.packets;
    st.delay_sum += d;
    st.scheduled_sum += scheduled;
    st.scheduled_sq += scheduled * scheduled;
    if (d > st.delay_max) st.delay_max = d;
    if (st.books) {
      auto& c = st.second[dst];
      ++c.first;
      c.second += d;
    }
  });
  if (st.books && (all || now >= st.next_books)) {
    WriteBooks(st, now);
    st.next_books = now + 1.0;
  }
}

[[noreturn]] void Usage(const char* why) {
  std::fprintf(stderr,
               "delay_stage: %s\nusage: delay_stage --queue N --delay-ms D [--jitter-ms J] "
               "[--seed S] [--max-held K] [--books FILE]\n",
               why);
  std::exit(2);
}

double Number(const char* flag, const char* v, double lo, double hi) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(v, &end);
  if (errno || end == v || *end || !(x >= lo && x <= hi))
    Usage((std::string(flag) + " = " + v + ": must be a number in [" + std::to_string(lo) + ", " +
           std::to_string(hi) + "]")
              .c_str());
  return x;
}

}  // namespace

namespace {

// The flags into st (the queue number returned); a bad one exits 2 (Usage).
int ParseFlags(int argc, char** argv, Stage* st) {
  int queue = -1;
  for (int i = 1; i < argc; i += 2) {
    const std::string f = argv[i];
    if (i + 1 >= argc) Usage((f + " needs a value").c_str());
    const char* v = argv[i + 1];
    if (f == "--queue")
      queue = static_cast<int>(Number("--queue", v, 0, 65535));
    else if (f == "--delay-ms")
      st->options.delay_s = Number("--delay-ms", v, 0, 10000) / 1000;
    else if (f == "--jitter-ms")
      st->options.jitter_s = Number("--jitter-ms", v, 0, 10000) / 1000;
    else if (f == "--seed")
      st->options.seed = static_cast<uint64_t>(Number("--seed", v, 0, 1e15));
    else if (f == "--max-held")
      st->options.max_held = static_cast<size_t>(Number("--max-held", v, 1, 1e6));
    else if (f == "--books") {
      st->books = std::fopen(v, "w");
      if (!st->books) Usage((std::string("--books ") + v + ": " + std::strerror(errno)).c_str());
      std::fprintf(st->books, "monotonic_s,dst,packets,delay_ms_mean\n");
    } else
      Usage(("unknown flag " + f).c_str());
  }
  if (queue < 0) Usage("--queue is required");
  if (st->options.jitter_s > st->options.delay_s)
    Usage("--jitter-ms must not exceed --delay-ms (no negative delay)");
  return queue;
}

// Holds and releases packets until SIGTERM or SIGINT.
void Serve(nfq_handle* h, Stage& st) {
  const int fd = nfq_fd(h);
  alignas(8) char buf[65536];
  while (!g_stop) {
    double now = Now();
    ReleaseDue(st, now, false);
    int wait_ms = 200;
    const bool holding = st.hold->held() > 0;
    if (holding) {
      const double dt = st.hold->NextRelease() - now;
      wait_ms = dt <= 0 ? 0 : static_cast<int>(dt * 1000);
      if (wait_ms > 200) wait_ms = 200;
    }
    pollfd p{fd, POLLIN, 0};
    // Sub-millisecond waits: poll takes whole ms, so the last part is a short sleep.
    if (holding && wait_ms == 0) {
      const double dt = st.hold->NextRelease() - Now();
      if (dt > 0) {
        timespec ts{0, static_cast<long>(dt * 1e9)};
        nanosleep(&ts, nullptr);
      }
      continue;
    }
    const int r = poll(&p, 1, wait_ms);
    if (r < 0 && errno != EINTR) break;
    if (r > 0) {
      for (int k = 0; k < 64; ++k) {  // drain what is there, bounded
        const ssize_t n = recv(fd, buf, sizeof buf, MSG_DONTWAIT);
        if (n <= 0) break;
        nfq_handle_packet(h, buf, static_cast<int>(n));
      }
    }
  }
  ReleaseDue(st, Now(), true);
}

// The closing line of books.
void PrintBooks(const Stage& st) {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const double cpu =
      ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + 1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  const double n = st.packets ? static_cast<double>(st.packets) : 1.0;
  const double sched_mean = st.scheduled_sum / n;
  const double sched_sd = std::sqrt(std::max(0.0, st.scheduled_sq / n - sched_mean * sched_mean));
  // Applied (as held, late releases included) and scheduled (as drawn): the second is the
  // stage's intent, whatever the machine's load; the difference is its lateness.
  std::printf(
      "delay_stage: %llu packets, delay mean %.2f ms max %.2f ms, scheduled mean %.2f ms sd "
      "%.2f ms, %llu dropped for a full hold, %.1f us of CPU a packet\n",
      static_cast<unsigned long long>(st.packets), 1e3 * st.delay_sum / n, 1e3 * st.delay_max,
      1e3 * sched_mean, 1e3 * sched_sd, static_cast<unsigned long long>(st.hold->overflow()),
      st.packets ? 1e6 * cpu / st.packets : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  Stage st;
  const int queue = ParseFlags(argc, argv, &st);
  st.hold = std::make_unique<wildfire::netlab::DelayHold>(st.options);
  nfq_handle* h = nfq_open();
  if (!h) {
    std::fprintf(stderr, "delay_stage: nfq_open: %s (needs root and nfnetlink_queue)\n",
                 std::strerror(errno));
    return 1;
  }
  nfq_bind_pf(h, AF_INET);  // needed by old kernels, a no-op on new ones
  st.q = nfq_create_queue(h, static_cast<uint16_t>(queue), &OnPacket, &st);
  if (!st.q) {
    std::fprintf(stderr, "delay_stage: cannot bind queue %d: %s\n", queue, std::strerror(errno));
    nfq_close(h);
    return 1;
  }
  nfq_set_mode(st.q, NFQNL_COPY_PACKET, 20);  // the IP header only
  nfq_set_queue_maxlen(st.q, static_cast<uint32_t>(st.options.max_held + 1024));
  nfnl_rcvbufsiz(nfq_nfnlh(h), 8 << 20);
  wildfire::netlab::StopOnSignals();
  std::printf(
      "delay_stage: queue %d, delay %.1f ms, jitter +-%.1f ms (uniform), in order per "
      "destination\n",
      queue, st.options.delay_s * 1e3, st.options.jitter_s * 1e3);
  std::fflush(stdout);
  Serve(h, st);
  PrintBooks(st);
  nfq_destroy_queue(st.q);
  nfq_close(h);
  return 0;
}
