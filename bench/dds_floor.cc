// dds_floor: what Fast DDS alone does on this machine for each distributed
// mode, with the project's own participants (discovery, transport, QoS
// profiles: dds/dds_node.h) and samples of the real sizes, and nothing of the
// model. Each worker is a process of its own (forked before any participant).
//
//   dds_floor barrier  --agents N --steps K [--answer waitset|listener] [--domain D]
//     Lockstep's round trip: a coordinator sends each agent its radio sample of
//     step k (wildfire/radio/uav_<i>, best effort, resent after resend_s as the
//     clock does), each answers with a state sample (wildfire/uav_state), and
//     step k + 1 starts when all N answered. Prints steps per second.
//   dds_floor exchange --agents N --rate HZ --seconds S [--domain D]
//     Free-running's all-to-all: every worker publishes a peer-state sample at
//     HZ (best effort) and takes what arrived once a period, as an agent's loop
//     does. Prints deliveries per second, CPU per delivery and the share of
//     loops that started more than a period late.
//     --senders K: only workers 0..K-1 publish (all take); it then prints the
//     senders' CPU per sample apart (with K = 1, what one beacon costs its sender).
//     --peer-multicast GROUP: the peer readers also listen on GROUP, so a writer
//     sends a sample once, to the group, not once per reader (DdsOptions).
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "config/flags.h"
#include "config/load_scenario.h"
#include "dds/convert.h"
#include "dds/dds_node.h"
#include "dds/session.h"

namespace wildfire {
namespace {

using eprosima::fastrtps::types::ReturnCode_t;

struct Options {
  std::string mode;
  int agents = 10;
  int steps = 3000;
  double rate_hz = 100;
  double seconds = 10;
  std::string answer = "waitset";
  int senders = 0;  // exchange: the workers that publish (0: all)
  DdsOptions dds;
};

double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_utime.tv_usec * 1e-6 + u.ru_stime.tv_sec +
         u.ru_stime.tv_usec * 1e-6;
}

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

Scenario TeamOf(int n) {
  Scenario s = DefaultScenario();
  s.team.uavs = n;
  return s;
}

// A state sample of the paper run's size.
msg::StateSample StateOf(int id, int step, const Camera& cam) {
  StateMsg m;
  m.state.id = id;
  m.state.step = step;
  m.state.p = Vec3(500 + id, 500, 60);
  SetFootprint(cam, &m);
  return ToMsg(m);
}

// A radio sample of the paper run's size: the receiver hears its nine peers.
msg::Radio RadioOf(int receiver, int step) {
  RadioMsg r;
  r.receiver = receiver;
  r.step = step;
  for (int j = 0; j < 9; ++j) r.heard.push_back({j, Vec3(500 + j, 500, 60)});
  return ToMsg(r);
}

bool WaitMatched(const std::function<bool()>& done, double timeout_s) {
  const double until = NowSeconds() + timeout_s;
  while (!done()) {
    if (NowSeconds() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// --- barrier -----------------------------------------------------------------

// Answers each new radio step with a state, from the listener thread.
class Answerer : public dds::DataReaderListener {
 public:
  Answerer(dds::DataWriter* w, int id, const Camera& cam) : w_(w), id_(id), cam_(cam) {}
  void on_data_available(dds::DataReader* r) override { Take(r); }
  // Returns false once the stop sample (step -1) came.
  bool Take(dds::DataReader* r) {
    msg::Radio m;
    dds::SampleInfo info;
    while (r->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (m.step() < 0) stop_ = true;
      if (m.step() <= last_) continue;  // a resend of a step answered
      last_ = m.step();
      msg::StateSample s = StateOf(id_, last_ + 1, cam_);
      w_->write(&s);
    }
    return !stop_;
  }
  bool stopped() const { return stop_; }

 private:
  dds::DataWriter* w_;
  int id_;
  Camera cam_;
  int last_ = -1;
  bool stop_ = false;
};

int BarrierAgent(const Options& o, int id) {
  const Scenario s = TeamOf(o.agents);
  DdsNode node(o.dds, Role::kAgent, "floor_agent_" + std::to_string(id), s, id);
  dds::DataWriter* state = node.Writer(Endpoint::kStateWriter);
  dds::DataReader* radio = node.Reader(Endpoint::kRadioReader, id);
  Answerer answer(state, id, Camera::FromConfig(s.camera));
  const double limit = NowSeconds() + 60 + o.steps * 0.1;  // bounded, whatever happens
  if (o.answer == "listener") {
    radio->set_listener(&answer, dds::StatusMask::data_available());
    while (!answer.stopped() && NowSeconds() < limit)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    radio->set_listener(nullptr);
    return 0;
  }
  ReaderWait wait;
  wait.Add(radio);
  while (answer.Take(radio) && NowSeconds() < limit) wait.Wait(0.5);
  return 0;
}

// One barrier step k: the radios out, then every agent's answer taken, the
// silent sent their radio again every resend_s as the clock does (best effort).
// False, with the silent named, once `limit` passes.
bool BarrierStep(const Options& o, int k, const std::vector<dds::DataWriter*>& radios,
                 dds::DataReader* states, ReaderWait& wait, double limit, long* resends) {
  const ProtocolTimeouts t;
  msg::StateSample m;
  dds::SampleInfo info;
  std::vector<bool> answered(o.agents, false);
  int left = o.agents;
  double sent = NowSeconds();
  for (int i = 0; i < o.agents; ++i) {
    msg::Radio r = RadioOf(i, k);
    radios[i]->write(&r);
  }
  while (left > 0) {
    while (states->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      const int id = m.uav_id();
      if (info.valid_data && id < o.agents && m.state().step() == k + 1 && !answered[id]) {
        answered[id] = true;
        --left;
      }
    }
    if (left == 0) break;
    if (NowSeconds() > limit) {
      std::string silent;
      for (int i = 0; i < o.agents; ++i)
        if (!answered[i]) silent += " " + std::to_string(i);
      std::fprintf(stderr, "dds_floor: step %d not complete by the time limit; silent agents:%s\n",
                   k + 1, silent.c_str());
      return false;
    }
    if (NowSeconds() - sent > t.resend_s) {
      for (int i = 0; i < o.agents; ++i)
        if (!answered[i]) {
          msg::Radio r = RadioOf(i, k);
          radios[i]->write(&r);
          ++*resends;
        }
      sent = NowSeconds();
    }
    wait.Wait(t.resend_s);
  }
  return true;
}

int BarrierCoordinator(const Options& o) {
  const Scenario s = TeamOf(o.agents);
  DdsNode node(o.dds, Role::kClock, "floor_coordinator", s);
  std::vector<dds::DataWriter*> radios;
  for (int i = 0; i < o.agents; ++i) radios.push_back(node.Writer(Endpoint::kRadioWriter, i));
  dds::DataReader* states = node.Reader(Endpoint::kStateReaderClock);
  ReaderWait wait;
  wait.Add(states);
  const bool matched = WaitMatched(
      [&] {
        dds::SubscriptionMatchedStatus st;
        states->get_subscription_matched_status(st);
        if (st.current_count < o.agents) return false;
        for (auto* w : radios) {
          dds::PublicationMatchedStatus p;
          w->get_publication_matched_status(p);
          if (p.current_count < 1) return false;
        }
        return true;
      },
      30 + 0.3 * o.agents);
  if (!matched) {
    std::fprintf(stderr, "dds_floor: the agents did not all match within the start-up time\n");
    return 1;
  }
  const int warmup = std::min(100, o.steps / 10);
  double start = 0;
  long resends = 0;
  // Bounded as the agents are: a step nobody completes within it is a failure, named.
  const double limit = NowSeconds() + 60 + o.steps * 0.1;
  for (int k = 0; k < warmup + o.steps; ++k) {
    if (k == warmup) start = NowSeconds();
    if (!BarrierStep(o, k, radios, states, wait, limit, &resends)) return 1;
  }
  const double wall = NowSeconds() - start;
  for (int i = 0; i < o.agents; ++i) {
    msg::Radio r = RadioOf(i, -1);
    for (int rep = 0; rep < 3; ++rep) radios[i]->write(&r);
  }
  std::printf(
      "barrier agents=%d answer=%s transport=%s steps=%d wall_s=%.3f steps_per_s=%.1f "
      "resends=%ld\n",
      o.agents, o.answer.c_str(), Name(o.dds.transport), o.steps, wall, o.steps / wall, resends);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  return 0;
}

// --- exchange ----------------------------------------------------------------

// One worker's figures, written to the parent through a pipe.
struct ExchangeFigures {
  long loops = 0, late = 0, deliveries = 0, sent = 0, failed = 0;
  double cpu_s = 0, wall_s = 0;
  double write_cpu_s = 0;  // the calling thread's CPU inside write() (a synchronous writer's sends)
  int sender = 0;
};

int SendersOf(const Options& o) { return o.senders > 0 ? o.senders : o.agents; }

int ExchangeWorker(const Options& o, int id, int out_fd) {
  const Scenario s = TeamOf(o.agents);
  ExchangeFigures f;
  f.sender = id < SendersOf(o);
  {
    DdsNode node(o.dds, Role::kAgent, "floor_peer_" + std::to_string(id), s, id);
    dds::DataWriter* w = node.Writer(Endpoint::kPeerWriter);
    dds::DataReader* r = node.Reader(Endpoint::kPeerReader);
    WaitMatched(
        [&] {
          dds::PublicationMatchedStatus st;
          w->get_publication_matched_status(st);
          return st.current_count >= o.agents - 1;
        },
        30 + 0.3 * o.agents);
    std::this_thread::sleep_for(std::chrono::seconds(1));  // every worker matched too
    const double period = 1.0 / o.rate_hz;
    const double cpu0 = CpuSeconds();
    const double start = NowSeconds();
    double next = start;
    msg::PeerState m;
    dds::SampleInfo info;
    msg::PeerState mine;
    mine.uav_id(static_cast<uint16_t>(id));
    while (NowSeconds() - start < o.seconds) {
      const double now = NowSeconds();
      if (now < next) {
        std::this_thread::sleep_for(std::chrono::duration<double>(next - now));
        continue;
      }
      ++f.loops;
      if (now - next > period) {  // an overrun, as the agents count it
        ++f.late;
        next = now;
      }
      while (r->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK)
        if (info.valid_data && m.uav_id() != id) ++f.deliveries;
      mine.step(static_cast<int32_t>(f.loops));
      if (f.sender) {
        const double cpu = ThreadCpuSeconds();
        if (w->write(&mine))
          ++f.sent;
        else
          ++f.failed;
        f.write_cpu_s += ThreadCpuSeconds() - cpu;
      }
      next += period;
    }
    f.wall_s = NowSeconds() - start;
    f.cpu_s = CpuSeconds() - cpu0;
  }
  if (write(out_fd, &f, sizeof f) != static_cast<ssize_t>(sizeof f)) return 1;
  return 0;
}

// Reads every worker's figures from `fd` and prints the exchange's line; 1 if some are missing.
int ReportExchange(const Options& o, int fd) {
  ExchangeFigures total, senders, f;
  int got = 0;
  while (read(fd, &f, sizeof f) == static_cast<ssize_t>(sizeof f)) {
    ++got;
    for (ExchangeFigures* t : {&total, &senders}) {
      if (t == &senders && !f.sender) continue;
      t->loops += f.loops;
      t->late += f.late;
      t->deliveries += f.deliveries;
      t->sent += f.sent;
      t->failed += f.failed;
      t->cpu_s += f.cpu_s;
      t->write_cpu_s += f.write_cpu_s;
      t->wall_s = std::max(t->wall_s, f.wall_s);
    }
  }
  if (got != o.agents) {
    std::fprintf(stderr, "dds_floor: %d of %d workers reported\n", got, o.agents);
    return 1;
  }
  const double due = o.rate_hz * total.wall_s * o.agents;
  std::printf(
      "exchange agents=%d senders=%d multicast=%s rate_hz=%g transport=%s wall_s=%.2f "
      "deliveries_per_s=%.0f delivered_of_sent=%.3f cpu_cores=%.2f cpu_us_per_delivery=%.1f "
      "sender_cpu_us_per_sample=%.1f write_cpu_us_per_sample=%.1f late_loops=%.2f%% "
      "loops_run=%.1f%%\n",
      o.agents, SendersOf(o), o.dds.peer_multicast.empty() ? "no" : o.dds.peer_multicast.c_str(),
      o.rate_hz, Name(o.dds.transport), total.wall_s, total.deliveries / total.wall_s,
      total.sent ? static_cast<double>(total.deliveries) / (total.sent * (o.agents - 1)) : 0,
      total.cpu_s / total.wall_s, 1e6 * total.cpu_s / std::max(1L, total.deliveries),
      1e6 * senders.cpu_s / std::max(1L, senders.sent),
      1e6 * senders.write_cpu_s / std::max(1L, senders.sent),
      100.0 * total.late / std::max(1L, total.loops), 100.0 * total.loops / due);
  return 0;
}

// --- the parent --------------------------------------------------------------

int Run(const Options& o) {
  const bool barrier = o.mode == "barrier";
  int fds[2];
  if (!barrier && pipe(fds) != 0) return 1;
  std::vector<pid_t> kids;
  for (int i = 0; i < o.agents; ++i) {
    const pid_t pid = fork();
    if (pid < 0) return 1;
    if (pid == 0) {
      int rc = 1;
      try {
        rc = barrier ? BarrierAgent(o, i) : ExchangeWorker(o, i, fds[1]);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "dds_floor worker %d: %s\n", i, e.what());
      }
      std::fflush(nullptr);
      _exit(rc);
    }
    kids.push_back(pid);
  }
  int rc = 0;
  if (barrier) {
    try {
      rc = BarrierCoordinator(o);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dds_floor: %s\n", e.what());
      rc = 1;
    }
  } else {
    // The discovery server for the workers: a participant, nothing else.
    const Scenario s = TeamOf(o.agents);
    DdsNode server(o.dds, Role::kClock, "floor_server", s);
    close(fds[1]);
    rc = ReportExchange(o, fds[0]);
  }
  for (pid_t p : kids) {
    int st = 0;
    // Bounded: a worker that does not end in 10 s is killed.
    for (int i = 0; i < 100 && waitpid(p, &st, WNOHANG) == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (waitpid(p, &st, WNOHANG) == 0) {
      kill(p, SIGKILL);
      waitpid(p, &st, 0);
    }
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) rc = 1;
  }
  return rc;
}

}  // namespace
}  // namespace wildfire

int main(int argc, char** argv) {
  using namespace wildfire;
  Options o;
  FlagSet f("dds_floor",
            "What Fast DDS alone does here for each distributed mode (the project's participants\n"
            "and sample sizes, nothing of the model): usage: dds_floor barrier|exchange [flags]");
  f.Choice("mode", &o.mode, {"barrier", "exchange"},
           "barrier (lockstep) or exchange (free running)");
  f.Int("agents", &o.agents, 1, 200, "N", "worker processes (default 10)");
  f.Int("steps", &o.steps, 1, 1000000, "K", "barrier: timed steps (default 3000)");
  f.Double("rate", &o.rate_hz, 1, 10000, "HZ",
           "exchange: samples per second per worker (default 100)");
  f.Double("seconds", &o.seconds, 1, 600, "S", "exchange: timed seconds (default 10)");
  f.Choice("answer", &o.answer, {"waitset", "listener"},
           "barrier: agents wait on a WaitSet (as the project's) or answer from the listener");
  f.Int("senders", &o.senders, 0, 200, "K",
        "exchange: only workers 0..K-1 publish, all take (default 0: all publish)");
  f.String("peer-multicast", &o.dds.peer_multicast, "GROUP",
           "exchange: the peer readers also listen on GROUP (239.255.0.0/16), so a writer "
           "sends each sample once, to the group");
  o.dds.AddTo(&f);
  try {
    if (!f.Parse(argc, argv)) {
      std::fputs(f.Usage().c_str(), stdout);
      return 0;
    }
    o.dds.Check(f);
    if (o.mode.empty()) throw ConfigError("--mode barrier or --mode exchange is required");
    if (o.mode == "exchange" && o.agents < 2)
      throw ConfigError("--agents: exchange needs 2 or more");
    if (o.senders > o.agents)
      throw ConfigError("--senders " + std::to_string(o.senders) + ": more than --agents " +
                        std::to_string(o.agents));
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "dds_floor: %s\n", e.what());
    return 2;
  }
  return Run(o);
}
