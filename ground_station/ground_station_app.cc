#include "ground_station_app.h"

#include <chrono>
#include <cstdio>

#include "convert.h"
#include "io/console.h"

namespace wildfire {

GroundStationApp::GroundStationApp(const Scenario& s, const CliOptions& o)
    : s_(s), o_(o), rec_(o.out_dir, s) {
  Connect();
}

void GroundStationApp::Connect() {
  feed_ptr_ = nullptr;
  feed_.reset();
  node_.reset();
  node_ = std::make_unique<DdsNode>(o_.domain, "ground_station", s_);
  feed_ = std::make_unique<WorldFeed>(*node_, s_, /*tick_history=*/true);
  feed_ptr_ = feed_.get();
  if (stop_) feed_->wait().Stop();
}

void GroundStationApp::Finish(bool completed) {
  char extra[400];
  std::snprintf(extra, sizeof extra,
                "{\"mode\": \"distributed\", \"wall_s\": %.3f, \"steps_per_s\": %.1f, \"completed\": %s, "
                "\"dropped_samples\": {\"fire_server\": %llu, \"ground_station\": %llu}}",
                wall_s_, wall_s_ > 0 ? last_step_ / wall_s_ : 0.0, completed ? "true" : "false",
                static_cast<unsigned long long>(server_dropped_), static_cast<unsigned long long>(feed_->dropped()));
  rec_.Finish(extra);
}

int GroundStationApp::Run() {
  using Clock = std::chrono::steady_clock;
  Clock::time_point start;
  bool started = false;
  ProgressLine progress(!o_.quiet && s_.output.progress);
  auto last_tick = Clock::now();
  const auto launched = Clock::now();
  auto connected = launched;
  bool server_gone = false;
  while (!stop_ && feed_->wait().Wait(500)) {
    feed_->Drain();
    if (!started && !feed_->Front()) {
      const auto now = Clock::now();
      if (now - launched > std::chrono::seconds(90)) {
        std::fprintf(stderr, "ground_station: heard no fire server on domain %d in 90 s\n", o_.domain);
        server_gone = true;
        break;
      }
      if (now - connected > std::chrono::seconds(10)) {
        std::fprintf(stderr, "ground_station: no tick in 10 s; replacing the participant\n");
        Connect();
        connected = Clock::now();
        continue;
      }
    }
    if (feed_->Front()) last_tick = Clock::now();
    if (started && Clock::now() - last_tick > std::chrono::seconds(60)) {
      std::fprintf(stderr, "ground_station: no tick for 60 s: the fire server is gone\n");
      server_gone = true;
      break;
    }
    while (const msg::Tick* tick = feed_->Front()) {
      if (!feed_->PrepareFront()) {
        // Never wait silently, and never forever: a frame that cannot be completed is a
        // failed run (a row computed on another frame would be silently wrong).
        if (view_wait_start_ == Clock::time_point{}) view_wait_start_ = Clock::now();
        const double waited = std::chrono::duration<double>(Clock::now() - view_wait_start_).count();
        if (waited > 5 * (view_wait_reports_ + 1)) {
          ++view_wait_reports_;
          std::fprintf(stderr, "ground_station: waiting %.0f s for the fire view: %s\n", waited,
                       feed_->MissingFront().c_str());
        }
        if (waited > 30) {
          rec_.Event(tick->step(), "view_incomplete", -1, feed_->MissingFront());
          Finish(false);
          return 5;
        }
        break;
      }
      view_wait_start_ = Clock::time_point{};
      view_wait_reports_ = 0;
      if (!started) {
        started = true;
        start = Clock::now();
      }
      const int k = tick->step();
      std::vector<UavState> alive;
      std::set<int> roster;
      for (const auto& m : tick->states()) {
        UavState u;
        std::string why;
        if (!FromMsg(m, s_.team.uavs, &u, &why)) continue;
        alive.push_back(u);
        roster.insert(u.id);
      }
      for (int id : roster_)
        if (!roster.count(id)) {
          lost_.insert(id);
          rec_.Lost(k, id, "no state within the deadline");
        }
      for (int id : roster)
        if (!roster_.count(id)) rec_.Event(k, "agent_joined", id, k == 0 ? "at start" : "late");
      roster_ = roster;
      server_dropped_ = tick->dropped_samples();
      const TeamMetrics m = rec_.Record(k, feed_->view(), alive);
      progress.Update(k, s_.steps, m);
      last_step_ = k;
      const bool done = tick->done();
      feed_->Pop();
      if (done) {
        progress.Done();
        wall_s_ = std::chrono::duration<double>(Clock::now() - start).count();
        rec_.Event(k, "finished", -1, "");
        Finish(true);
        if (!o_.quiet) PrintSummaryTable(stdout, rec_.summary(), wall_s_, rec_.dir());
        return 0;
      }
    }
  }
  progress.Done();
  if (started) wall_s_ = std::chrono::duration<double>(Clock::now() - start).count();
  rec_.Event(last_step_, server_gone ? "server_lost" : "interrupted", -1, "");
  Finish(false);
  return server_gone ? 4 : 130;
}

}  // namespace wildfire
