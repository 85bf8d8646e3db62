// The ground station's live view: one page in the browser that shows the run
// while it goes (ground_station --live PORT, run_swarm.sh --live PORT).
//
// LiveSink stands between the station and its RunRecorder: every row goes on
// to the recorder unchanged, and at most every `frame_period_s` of wall time
// (and at the last step) the sink also takes a frame of what the station holds
// (the fire view, the alive UAVs, the links, the last metrics) for the page.
// The frame is built on the station's thread, a few hundred microseconds at
// most; the HTTP threads only copy strings that are ready, so a browser never
// slows the run (docs/live.md has the measurement).
//
// LiveServer serves, read-only, on `bind:port` (loopback unless told):
//   GET /          the page (ground_station/live/index.html, compiled in)
//   GET /state     the latest frame as JSON
//   GET /events    server-sent events: the frames as they come, each with the
//                  metrics points the client has not had yet; ?for_s=S ends
//                  the stream after S wall seconds (a headless browser's test)
// Nothing the page can send changes the run: there is no other route.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "config/flags.h"
#include "config/mode.h"
#include "config/scenario.h"
#include "io/run_recorder.h"
#include "model/coverage.h"
#include "protocol/row_sink.h"

namespace httplib {
class Server;
}

namespace wildfire {

struct LiveFlags {
  int port = 0;  // 0: no live view
  std::string bind = "127.0.0.1";
  bool hold = false;
  void AddTo(FlagSet* flags);
  // Throws ConfigError naming the flag: --live-bind or --live-hold without
  // --live, or an address that cannot be bound now (a port in use, an address
  // this host does not have).
  void Check(const FlagSet& flags) const;
};

// What the page is sent: the latest frame, the fire raster of the latest
// revision, and the metrics points so far. Written by the station's thread,
// read by the HTTP threads.
class LiveState {
 public:
  struct Point {
    int step;
    double t_s, cost, border_covered, min_sep_m;
    int alive, heard_components;
  };
  // One client's place in the stream.
  struct Cursor {
    uint64_t frame = 0;
    int raster = -1;
    size_t points = 0;
  };

  // The frame (JSON) and, when the fire's revision changed, its raster.
  void Publish(std::string frame, std::shared_ptr<const std::string> raster, int raster_id,
               std::vector<Point> new_points);
  // The run is over: streams end once they have sent the last frame.
  void Close();
  // Waits up to `wait_s` for a frame newer than the cursor's; returns the
  // event to send ("" when there is none yet) and whether the stream goes on.
  bool Next(Cursor* c, double wait_s, std::string* event);
  std::string Snapshot();
  // Streams opened, and frames sent over them all, so far.
  void CountStream();
  uint64_t streams();
  uint64_t frames_sent();

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  uint64_t frame_id_ = 0;
  std::string frame_ = "{}";
  std::shared_ptr<const std::string> raster_;
  int raster_id_ = -1;
  std::vector<Point> points_;
  bool closed_ = false;
  uint64_t streams_ = 0, frames_sent_ = 0;
};

// The RowSink the station writes to when the live view is on.
class LiveSink : public RowSink {
 public:
  LiveSink(const Scenario& s, Mode mode, RunRecorder* rec, LiveState* live);

  void Record(int step, const FireView& view, const std::vector<UavState>& alive,
              const FreeRunningColumns* extra) override;
  void WriteLinks(const std::vector<LinkRow>& rows) override { rec_->WriteLinks(rows); }
  void WriteHeard(int step, const std::vector<HeardRow>& rows) override;
  void Event(int step, const std::string& kind, int uav_id, const std::string& detail) override;
  void Lost(int step, int uav_id, const std::string& detail) override;
  void Rejoined(int step, int uav_id, const std::string& detail) override;

  // The run ended (`why`: done, failed, interrupted): the last frame says so.
  void End(const std::string& why);

 private:
  void Frame(int step, const FireView& view, const std::vector<UavState>& alive);
  std::shared_ptr<const std::string> Raster(const FireView& view);

  Scenario s_;
  bool free_running_;
  Camera cam_;
  RunRecorder* rec_;
  LiveState* live_;
  static constexpr double kFramePeriodS = 1.0 / 3;  // 3 updates a second (the page wants 2 or more)
  int point_every_ = 1;
  double started_ = -1, last_frame_ = -1;
  // Free running: the frame of a step waits for its heard links.
  struct Due {
    int step = -1;
    const FireView* view = nullptr;  // only between Record and WriteHeard of one step
    std::vector<UavState> alive;
  } due_;
  nlohmann::json last_;  // the last frame sent
  std::vector<HeardRow> heard_;
  int heard_components_ = -1;
  int raster_revision_ = -2, raster_epoch_ = -1, raster_id_ = -1;
  std::shared_ptr<const std::string> raster_;
  std::vector<LiveState::Point> pending_;
  struct EventRow {
    int step, uav;
    std::string kind;
  };
  std::vector<EventRow> events_;
  int lost_ = 0, rejoined_ = 0;
};

// The page's routes (above) on `server`, serving `live`; the server is the caller's
// (LiveServer's, or a test's that feeds it requests).
void AddLiveRoutes(httplib::Server* server, LiveState* live);

class LiveServer {
 public:
  // Binds now (throws ConfigError naming --live when it cannot) and serves on a
  // thread of its own until destroyed.
  LiveServer(const LiveFlags& f, LiveState* live);
  ~LiveServer();
  std::string url() const;

 private:
  LiveFlags f_;
  LiveState* live_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
};

}  // namespace wildfire
