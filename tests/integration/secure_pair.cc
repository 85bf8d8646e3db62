// secure_pair: the keystore's documents against real Fast DDS 2.9.1.
//
//   secure_pair checks  --keystore DIR --domain D
//   secure_pair latency --keystore DIR|--plain --domain D [--samples N] [--payload-bytes B]
//   secure_pair probe   --keystore DIR --domain D --identity NAME --writer|--reader TOPIC
//   [--partition P]
//                       [--no-check]
//
// checks: every participant of the run lives in this process, with intraprocess delivery
// off so that all traffic crosses a real transport (shared memory or UDP) and the security
// plugins. It expects (each line "ok: ..." or "FAIL: ..."):
//   fire_server -> ground_station on wildfire/tick, both secured: samples arrive;
//   an unsecured participant on the same domain: no match, no sample;
//   the expired identity (real CA) and the foreign-CA identity: no sample, and says whether
//     create_participant failed or the participant was made and never matched;
//   uav_2: a wildfire/uav_state writer in partition uav_3 (or the default partition, or a
//     wildfire/tick writer) is refused (create_datawriter returns null); in partition uav_2
//     it is made, and a ground_station reader in partition uav_* matches it and gets samples.
// Expects in DIR the bad identities bad_expired and bad_foreign of make_bad_identity.sh.
// latency: fire_server writes wildfire/tick, ground_station echoes each sample on
// wildfire/station (the topics their permissions allow), reliable; prints the round-trip
// percentiles. --plain runs the same pair without security.
// probe: whether NAME's permissions let it create one endpoint; prints "created" or "refused".
// --no-check skips CheckKeystore (to see what Fast DDS itself does with a bad file).
// Exit status: 0 all ok (probe: created), 1 a check failed (probe: refused), 2 bad arguments.
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "dds/security.h"
#include "secure_pairPubSubTypes.h"

namespace {

namespace dds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using wildfire_test::SecurePing;

// Bounds for what must happen; generous because a loaded 2-core machine slows the
// authentication handshakes several-fold. A check that passes returns as soon as it can.
constexpr auto kMatchTimeout = std::chrono::seconds(30);
constexpr int kSamplesWanted = 10;
constexpr auto kQuietPeriod = std::chrono::seconds(4);  // how long a refused peer must stay silent
constexpr auto kPoll = std::chrono::milliseconds(20);

uint64_t NowNs() {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
          .count());
}

bool WaitFor(const std::function<bool()>& done, Clock::duration timeout) {
  const auto deadline = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(kPoll);
  }
  return true;
}

// One participant and the entities it made; deletes them in the order Fast DDS needs.
class Participant {
 public:
  // files == nullptr: an unsecured participant. participant() is null when Fast DDS refused it.
  Participant(int domain, const wildfire::SecurityFiles* files, const std::string& name)
      : name_(name) {
    dds::DomainParticipantQos qos;
    qos.name(name);
    if (files != nullptr) wildfire::ApplySecurity(*files, &qos);
    participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(domain, qos);
    if (participant_ != nullptr) type_.register_type(participant_);
  }
  ~Participant() {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds::DomainParticipant* participant() const { return participant_; }

  // Null when refused (by the permissions, for a secured participant).
  dds::DataWriter* Writer(const std::string& topic, const std::string& partition) {
    dds::PublisherQos pqos = dds::PUBLISHER_QOS_DEFAULT;
    if (!partition.empty()) pqos.partition().push_back(partition.c_str());
    dds::Publisher* pub = participant_->create_publisher(pqos);
    if (pub == nullptr) return nullptr;
    dds::DataWriterQos wqos = dds::DATAWRITER_QOS_DEFAULT;
    wqos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    wqos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    wqos.history().depth = 10;
    return pub->create_datawriter(Topic(topic), wqos);
  }

  dds::DataReader* Reader(const std::string& topic, const std::string& partition) {
    dds::SubscriberQos sqos = dds::SUBSCRIBER_QOS_DEFAULT;
    if (!partition.empty()) sqos.partition().push_back(partition.c_str());
    dds::Subscriber* sub = participant_->create_subscriber(sqos);
    if (sub == nullptr) return nullptr;
    dds::DataReaderQos rqos = dds::DATAREADER_QOS_DEFAULT;
    rqos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    rqos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    rqos.history().depth = 10;
    return sub->create_datareader(Topic(topic), rqos);
  }

 private:
  dds::Topic* Topic(const std::string& name) {
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    dds::Topic* topic =
        participant_->create_topic(name, type_.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) throw std::runtime_error(name_ + ": cannot create topic " + name);
    topics_[name] = topic;
    return topic;
  }

  std::string name_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::TypeSupport type_{new wildfire_test::SecurePingPubSubType()};
  std::map<std::string, dds::Topic*> topics_;
};

int Matched(dds::DataWriter* w) {
  dds::PublicationMatchedStatus s;
  w->get_publication_matched_status(s);
  return s.current_count;
}
int Matched(dds::DataReader* r) {
  dds::SubscriptionMatchedStatus s;
  r->get_subscription_matched_status(s);
  return s.current_count;
}

int TakeAll(dds::DataReader* r) {
  int n = 0;
  SecurePing sample;
  dds::SampleInfo info;
  while (r->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) ++n;
  }
  return n;
}

// Writes a sample every 50 ms for `period`, or until `reader` got `enough`, and returns what
// it got.
int WriteFor(dds::DataWriter* w, dds::DataReader* r, Clock::duration period, int enough = 1 << 30) {
  int got = 0;
  SecurePing ping;
  const auto end = Clock::now() + period;
  for (uint32_t seq = 0; Clock::now() < end && got < enough; ++seq) {
    ping.seq(seq);
    ping.stamp_ns(NowNs());
    w->write(&ping);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    got += TakeAll(r);
  }
  return got + TakeAll(r);
}

class Report {
 public:
  void Check(bool ok, const std::string& what) {
    std::printf("%s: %s\n", ok ? "ok" : "FAIL", what.c_str());
    std::fflush(stdout);
    if (!ok) ++failures_;
  }
  int failures() const { return failures_; }

 private:
  int failures_ = 0;
};

// A peer that must get nothing from fire_server's tick writer `w`: prints how it was kept out.
void ExpectShutOut(Report* report, int domain, const wildfire::SecurityFiles* files,
                   const std::string& label, dds::DataWriter* w) {
  Participant intruder(domain, files, label);
  if (intruder.participant() == nullptr) {
    report->Check(
        true, label + ": create_participant returned null (Fast DDS refused the local identity)");
    return;
  }
  dds::DataReader* r = intruder.Reader("wildfire/tick", "");
  if (r == nullptr) {
    report->Check(true, label + ": participant made, create_datareader returned null");
    return;
  }
  const int got = WriteFor(w, r, kQuietPeriod);
  report->Check(
      got == 0 && Matched(r) == 0,
      label + ": participant and reader made; in " +
          std::to_string(std::chrono::duration_cast<std::chrono::seconds>(kQuietPeriod).count()) +
          " s of writing: matched " + std::to_string(Matched(r)) + ", received " +
          std::to_string(got));
}

int RunChecks(const std::string& keystore, int domain) {
  Report report;
  auto files = [&](const std::string& identity) {
    return wildfire::CheckKeystore(keystore, identity);
  };
  const wildfire::SecurityFiles fire_files = files("fire_server");
  const wildfire::SecurityFiles station_files = files("ground_station");

  Participant fire(domain, &fire_files, "fire_server");
  Participant station(domain, &station_files, "ground_station");
  report.Check(fire.participant() != nullptr && station.participant() != nullptr,
               "secured fire_server and ground_station participants created");
  if (fire.participant() == nullptr || station.participant() == nullptr) return 1;
  dds::DataWriter* tick_w = fire.Writer("wildfire/tick", "");
  dds::DataReader* tick_r = station.Reader("wildfire/tick", "");
  report.Check(tick_w != nullptr && tick_r != nullptr,
               "fire_server tick writer and ground_station tick reader created");
  if (tick_w == nullptr || tick_r == nullptr) return 1;
  const auto t0 = Clock::now();
  const bool matched =
      WaitFor([&] { return Matched(tick_w) == 1 && Matched(tick_r) == 1; }, kMatchTimeout);
  const auto match_ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0).count();
  report.Check(matched,
               "secured tick writer and reader matched in " + std::to_string(match_ms) + " ms");
  const int got = WriteFor(tick_w, tick_r, kMatchTimeout, kSamplesWanted);
  report.Check(got >= kSamplesWanted,
               "secured: ground_station received " + std::to_string(got) + " tick samples");

  // The wrong ones: none may receive anything.
  ExpectShutOut(&report, domain, nullptr, "unsecured participant", tick_w);
  try {
    files("bad_expired");
    report.Check(false, "CheckKeystore accepted bad_expired");
  } catch (const wildfire::SecurityError& e) {
    report.Check(true, std::string("CheckKeystore refuses: ") + e.what());
  }
  // Past CheckKeystore anyway (as a process that skipped it would): what Fast DDS does.
  const std::filesystem::path dir = std::filesystem::absolute(keystore).lexically_normal();
  auto unchecked = [&](const std::string& identity, const std::string& identity_ca) {
    const std::filesystem::path own = dir / "identities" / identity;
    wildfire::SecurityFiles f = station_files;
    f.identity = identity;
    f.identity_ca = identity_ca;
    f.certificate = (own / "cert.pem").string();
    f.private_key = (own / "key.pem").string();
    f.permissions = (own / "permissions.p7s").string();
    return f;
  };
  const wildfire::SecurityFiles expired = unchecked("bad_expired", station_files.identity_ca);
  ExpectShutOut(&report, domain, &expired, "expired identity (real identity CA)", tick_w);
  const wildfire::SecurityFiles foreign_own_ca =
      unchecked("bad_foreign", (dir / "identities/bad_foreign/identity_ca.pem").string());
  ExpectShutOut(&report, domain, &foreign_own_ca, "foreign identity trusting its own CA", tick_w);
  const wildfire::SecurityFiles foreign_real_ca =
      unchecked("bad_foreign", station_files.identity_ca);
  ExpectShutOut(&report, domain, &foreign_real_ca, "foreign identity given the real identity CA",
                tick_w);

  // The partition binding of uav_2.
  const wildfire::SecurityFiles uav_files = files("uav_2");
  Participant uav(domain, &uav_files, "uav_2");
  report.Check(uav.participant() != nullptr, "secured uav_2 participant created");
  if (uav.participant() == nullptr) return 1;
  report.Check(
      uav.Writer("wildfire/uav_state", "uav_3") == nullptr,
      "uav_2: uav_state writer in partition uav_3 refused (create_datawriter returned null)");
  report.Check(uav.Writer("wildfire/uav_state", "") == nullptr,
               "uav_2: uav_state writer in the default partition refused");
  report.Check(uav.Writer("wildfire/tick", "") == nullptr,
               "uav_2: tick writer refused (not granted)");
  report.Check(
      station.Reader("wildfire/uav_state", "") == nullptr,
      "ground_station: uav_state reader in the default partition refused (granted uav_* only)");
  dds::DataWriter* state_w = uav.Writer("wildfire/uav_state", "uav_2");
  report.Check(state_w != nullptr, "uav_2: uav_state writer in partition uav_2 created");
  dds::DataReader* state_r = station.Reader("wildfire/uav_state", "uav_*");
  report.Check(state_r != nullptr, "ground_station: uav_state reader in partition uav_* created");
  dds::DataReader* tick_uav = uav.Reader("wildfire/tick", "");
  report.Check(tick_uav != nullptr, "uav_2: tick reader in the default partition created");
  if (state_w == nullptr || state_r == nullptr || tick_uav == nullptr) return 1;
  report.Check(
      WaitFor([&] { return Matched(state_w) == 1 && Matched(state_r) == 1; }, kMatchTimeout),
      "uav_2's writer (uav_2) and ground_station's reader (uav_*) matched");
  const int states = WriteFor(state_w, state_r, kMatchTimeout, kSamplesWanted);
  report.Check(states >= kSamplesWanted,
               "ground_station received " + std::to_string(states) + " uav_state samples");
  report.Check(WaitFor([&] { return Matched(tick_w) == 2; }, kMatchTimeout),
               "fire_server's tick writer matched ground_station and uav_2");
  std::printf("%d failed\n", report.failures());
  return report.failures() == 0 ? 0 : 1;
}

// Round trips fire_server --tick--> ground_station --station--> fire_server.
int RunLatency(const std::string& keystore, int domain, int samples, int payload_bytes) {
  std::unique_ptr<wildfire::SecurityFiles> ping_files, echo_files;
  if (!keystore.empty()) {
    ping_files =
        std::make_unique<wildfire::SecurityFiles>(wildfire::CheckKeystore(keystore, "fire_server"));
    echo_files = std::make_unique<wildfire::SecurityFiles>(
        wildfire::CheckKeystore(keystore, "ground_station"));
  }
  Participant ping(domain, ping_files.get(), "fire_server");
  Participant echo(domain, echo_files.get(), "ground_station");
  if (ping.participant() == nullptr || echo.participant() == nullptr) {
    std::fprintf(stderr, "secure_pair: create_participant failed\n");
    return 1;
  }
  dds::DataWriter* ping_w = ping.Writer("wildfire/tick", "");
  dds::DataReader* ping_r = ping.Reader("wildfire/station", "");
  dds::DataWriter* echo_w = echo.Writer("wildfire/station", "");
  dds::DataReader* echo_r = echo.Reader("wildfire/tick", "");
  if (ping_w == nullptr || ping_r == nullptr || echo_w == nullptr || echo_r == nullptr) {
    std::fprintf(stderr, "secure_pair: an endpoint was refused\n");
    return 1;
  }
  if (!WaitFor(
          [&] {
            return Matched(ping_w) == 1 && Matched(ping_r) == 1 && Matched(echo_w) == 1 &&
                   Matched(echo_r) == 1;
          },
          kMatchTimeout)) {
    std::fprintf(stderr, "secure_pair: the pair did not match in 30 s\n");
    return 1;
  }
  std::atomic<bool> stop{false};
  std::thread echo_thread([&] {
    dds::WaitSet ws;
    echo_r->get_statuscondition().set_enabled_statuses(dds::StatusMask::data_available());
    ws.attach_condition(echo_r->get_statuscondition());
    SecurePing s;
    dds::SampleInfo info;
    while (!stop) {
      dds::ConditionSeq active;
      ws.wait(active, eprosima::fastrtps::Duration_t(0, 100000000));
      while (echo_r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) echo_w->write(&s);
      }
    }
  });
  dds::WaitSet ws;
  ping_r->get_statuscondition().set_enabled_statuses(dds::StatusMask::data_available());
  ws.attach_condition(ping_r->get_statuscondition());
  std::vector<double> rtt_us;
  const int warmup = 100;
  SecurePing s, back;
  s.payload(std::vector<uint8_t>(static_cast<size_t>(payload_bytes), 0x5a));
  dds::SampleInfo info;
  int lost = 0;
  const auto t0 = Clock::now();
  for (int i = 0; i < warmup + samples; ++i) {
    s.seq(static_cast<uint32_t>(i));
    s.stamp_ns(NowNs());
    ping_w->write(&s);
    bool got = false;
    const auto deadline = Clock::now() + std::chrono::seconds(1);
    while (!got && Clock::now() < deadline) {
      dds::ConditionSeq active;
      ws.wait(active, eprosima::fastrtps::Duration_t(0, 100000000));
      while (ping_r->take_next_sample(&back, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data && back.seq() == s.seq()) got = true;
      }
    }
    if (!got) ++lost;
    if (got && i >= warmup) rtt_us.push_back(static_cast<double>(NowNs() - s.stamp_ns()) / 1e3);
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  stop = true;
  echo_thread.join();
  if (rtt_us.empty()) {
    std::fprintf(stderr, "secure_pair: no round trip completed\n");
    return 1;
  }
  std::sort(rtt_us.begin(), rtt_us.end());
  auto pct = [&](double p) {
    return rtt_us[static_cast<size_t>(p * static_cast<double>(rtt_us.size() - 1))];
  };
  std::printf(
      "latency %s, %d-byte payload: %zu round trips, lost %d; rtt p50 %.0f us, p90 %.0f us, p99 "
      "%.0f us; "
      "%.0f round trips/s\n",
      keystore.empty() ? "unsecured" : "secured", payload_bytes, rtt_us.size(), lost, pct(0.5),
      pct(0.9), pct(0.99), static_cast<double>(warmup + samples) / wall_s);
  return 0;
}

int RunProbe(const std::string& keystore, int domain, const std::string& identity, bool writer,
             const std::string& topic, const std::string& partition, bool check) {
  wildfire::SecurityFiles files;
  if (check) {
    files = wildfire::CheckKeystore(keystore, identity);
  } else {
    const std::filesystem::path dir = std::filesystem::absolute(keystore).lexically_normal();
    const std::filesystem::path own = dir / "identities" / identity;
    files = {identity,
             (dir / "ca/identity_ca.pem").string(),
             (dir / "ca/permissions_ca.pem").string(),
             (dir / "governance.p7s").string(),
             (own / "cert.pem").string(),
             (own / "key.pem").string(),
             (own / "permissions.p7s").string()};
  }
  Participant p(domain, &files, identity);
  if (p.participant() == nullptr) {
    std::printf("%s: create_participant refused\n", identity.c_str());
    return 1;
  }
  const bool made =
      writer ? p.Writer(topic, partition) != nullptr : p.Reader(topic, partition) != nullptr;
  std::printf("%s %s %s partition '%s': %s\n", identity.c_str(), writer ? "writer" : "reader",
              topic.c_str(), partition.c_str(), made ? "created" : "refused");
  return made ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string mode = argc > 1 ? argv[1] : "";
  std::string keystore, identity, topic, partition;
  bool plain = false, writer = false, check = true;
  int domain = -1, samples = 2000, payload_bytes = 0;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--keystore" && has_value) {
      keystore = argv[++i];
    } else if (a == "--domain" && has_value) {
      domain = std::atoi(argv[++i]);
    } else if (a == "--samples" && has_value) {
      samples = std::atoi(argv[++i]);
    } else if (a == "--payload-bytes" && has_value) {
      payload_bytes = std::atoi(argv[++i]);
    } else if (a == "--identity" && has_value) {
      identity = argv[++i];
    } else if ((a == "--writer" || a == "--reader") && has_value) {
      writer = a == "--writer";
      topic = argv[++i];
    } else if (a == "--partition" && has_value) {
      partition = argv[++i];
    } else if (a == "--no-check") {
      check = false;
    } else if (a == "--plain") {
      plain = true;
    } else {
      std::fprintf(stderr, "secure_pair: unknown argument '%s'\n", a.c_str());
      return 2;
    }
  }
  if ((mode != "checks" && mode != "latency" && mode != "probe") || domain < 0 || domain > 232 ||
      samples < 1 || payload_bytes < 0 || payload_bytes > (1 << 20) ||
      (keystore.empty() != plain) || (mode != "latency" && plain) ||
      (mode == "probe" && (identity.empty() || topic.empty()))) {
    std::fprintf(stderr,
                 "usage: secure_pair checks --keystore DIR --domain D\n"
                 "       secure_pair latency --keystore DIR|--plain --domain D [--samples N] "
                 "[--payload-bytes B]\n"
                 "       secure_pair probe --keystore DIR --domain D --identity NAME "
                 "--writer|--reader TOPIC "
                 "[--partition P] [--no-check]\n");
    return 2;
  }
  // Participants in one process would otherwise hand samples over in memory, past the
  // transports and the crypto plugin.
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  try {
    if (mode == "probe")
      return RunProbe(keystore, domain, identity, writer, topic, partition, check);
    return mode == "checks" ? RunChecks(keystore, domain)
                            : RunLatency(keystore, domain, samples, payload_bytes);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "secure_pair: %s\n", e.what());
    return 1;
  }
}
