// The lab's channel, online: the MAC of every node of the lab on one shared Air
// (common/radio/channel.h, the model the lockstep clock's software channel runs too), fed with
// the packets the nodes send as they are sent and answering, per packet, deliver or drop.
//
// A frame is one transmission. The copies of one datagram a node sends to several receivers
// (Fast DDS sends a sample to each reader's locator, byte for byte the same) are folded into
// one frame while it is queued or on the air: same sender, same payload (its key). Each copy is
// then delivered if its receiver heard the frame (Air::Heard: in range, no overlap it hears,
// not sending itself) and dropped otherwise, once the frame is settled (on the air for its
// airtime and the longest propagation after).
//
// A node sends its frames one at a time, in order (a FIFO of queue_packets frames; a frame
// that finds it full is dropped, with its copies). Under ALOHA the head goes on the air when
// the node's previous frame has ended; under CSMA it first senses the channel and, while a
// transmission it senses is on the air, waits an exponential backoff and senses again
// (non-persistent), dropped after max_attempts. Times are the run's simulated seconds; the
// caller maps its clock to them (wall * speed).
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <tuple>
#include <utility>
#include <vector>

#include "radio/channel.h"
#include "util/rng.h"

namespace wildfire {

struct MacOptions {
  ChannelParams params;
  int queue_packets = 50;
  uint64_t seed = 1;
  // A copy that arrives at most this long after the first copy of its frame belongs to it, even
  // once the frame has ended or been settled (then its verdict is given at once, by what its
  // receiver heard of the frame): the copies of one sample are one transmission, however long
  // the sender's kernel took to hand them over.
  double fold_s = 0;
  // Keep the per-pair books (pair_books() and the rest; the lab's network.csv). The software
  // channel, which needs only the verdicts, turns them off.
  bool pair_books = true;
};

// Per node and second of simulated time (channel.csv).
struct NodeSecond {
  long transmissions = 0;  // frames put on the air
  long attempts = 0;       // times it sensed (CSMA) or took (ALOHA) the air
  double airtime_s = 0;    // its own frames' airtime
  double busy_s = 0;       // time a transmission it senses (its own included) was on the air
  double defer_s = 0;      // time its head frame waited for a busy channel (CSMA backoff)
  int queue_max = 0;       // the longest its queue was
  long queue_dropped = 0;  // frames dropped for a full queue
  long delivered = 0;      // copies of its frames heard (by the second the frame started)
  long collided = 0;       // copies of its frames lost to an overlap (same)
};

// Per ordered pair (channel_pairs.csv): copies handed to the channel and what became of them.
struct PairBooks {
  long copies = 0;
  long delivered = 0;
  long collided = 0;       // in range, lost to an overlap (or the receiver sending)
  long out_of_range = 0;   // beyond the radio's range
  long queue_dropped = 0;  // the sender's queue was full (or the MAC gave up)
  double airtime_s = 0;    // the airtime of the frames that carried its copies (heard or not)
};

// What an RTPS message carries, as FoldKey reads it (bits).
enum Carried : unsigned {
  kNoData = 0,
  kData = 1u << 0,      // a DATA or DATA_FRAG: a sample
  kUserData = 1u << 1,  // a sample of an application's writer (entity kind 0b00xxxxxx), not of
                        // Fast DDS's builtin discovery and liveliness endpoints (0b11xxxxxx)
};

// The key under which the copies of one datagram fold into one frame: for an RTPS message, its
// sender's GUID prefix and every DATA or DATA_FRAG in it (writer id, sequence number, fragment),
// so that the copies Fast DDS addresses to each reader (INFO_DST and reader ids differ) are one
// transmission; for an RTPS message without data (heartbeats, acknacks, gaps: each for its own
// reader) and any other payload, the payload itself. Never reads past len. *carried (if
// given): what it carried (Carried bits).
uint64_t FoldKey(const unsigned char* payload, int len, unsigned* carried = nullptr);

class ChannelMac {
 public:
  // (node whose packet it is, the packet's id in that node's queue, deliver?)
  using Verdict = std::function<void(int node, uint32_t packet, bool accept)>;

  ChannelMac(const MacOptions& options, std::vector<Vec3> nodes, Verdict verdict);

  // A copy that node src sends to node dst at t (not before the last Advance), of `bytes` on
  // the air and payload key `key`. Runs what was due before t first.
  // `carried`: what it carries (FoldKey): frames of data are counted in data_frames(), copies
  // of user data are booked in user_pair_books() too.
  void Arrive(double t, int src, int dst, uint32_t packet, uint64_t key, int bytes,
              unsigned carried = kData | kUserData);
  // The copies (receiver, packet) of one datagram, all arriving at t: as many Arrive calls
  // (the same verdicts), with one Advance.
  void ArriveAll(double t, int src, const std::vector<std::pair<int, uint32_t>>& copies,
                 uint64_t key, int bytes, unsigned carried = kData | kUserData);
  // Runs every MAC event and verdict due by t, in time order.
  void Advance(double t);
  // When the next event is due (+inf when nothing is queued or on the air).
  double NextEvent() const;
  // Delivers every copy still held (the medium stops; nothing is left in the kernel's queue).
  void Flush();
  void Move(int node, const Vec3& p) { air_.Move(node, p); }

  double Airtime(int bytes) const { return air_.Airtime(bytes); }
  // Books: per node, its seconds from 0 (a map: only the seconds it was active).
  const std::vector<std::map<long, NodeSecond>>& node_books() const { return node_books_; }
  const std::map<std::pair<int, int>, PairBooks>& pair_books() const { return pair_books_; }
  // The same, of the copies of user data only (the application's samples: the peer states).
  const std::map<std::pair<int, int>, PairBooks>& user_pair_books() const {
    return user_pair_books_;
  }
  // The same per ordered pair and second (src, dst, second): a copy in the second it arrived,
  // its outcome in the second its frame started (or was dropped).
  const std::map<std::tuple<int, int, long>, PairBooks>& pair_seconds() const {
    return pair_seconds_;
  }
  long frames() const { return frames_; }
  long flushed() const { return flushed_; }
  long data_frames() const { return data_frames_; }
  long data_bytes() const { return data_bytes_; }  // of the data frames, summed
  // Copies that joined their frame after its airtime (within fold_s), and the longest time
  // from a frame's first copy to one that joined it.
  long late_copies() const { return late_copies_; }
  double max_spread_s() const { return max_spread_s_; }
  long held() const { return held_; }

 private:
  struct Copy {
    int dst;
    uint32_t packet;
  };
  struct Frame {
    int src = 0;
    uint64_t key = 0;
    int bytes = 0;
    double next_s = 0;  // its next MAC event (queued) or its settling (on the air)
    int attempts = 0;
    long tx = -1;        // on the air: its transmission
    bool user = false;   // it carries user data
    double first_s = 0;  // its first copy's arrival
    std::vector<Copy> copies;
  };
  struct Node {
    std::deque<std::unique_ptr<Frame>> queue;   // not yet on the air, head first
    std::deque<std::unique_ptr<Frame>> air;     // on the air or settling, in start order
    std::deque<std::unique_ptr<Frame>> recent;  // settled within fold_s of their first copy
    double own_end = -std::numeric_limits<double>::infinity();
    double busy_end = -std::numeric_limits<double>::infinity();  // as it senses the air
    long book_second = std::numeric_limits<long>::min();         // SecondOf's last answer
    NodeSecond* book = nullptr;
    // Its two events in events_ (kSettle: its oldest frame on the air settles; kStep: its head
    // frame's next MAC event): listed, at what time, and the generation of the listed entry
    // (an entry of an older generation is stale, skipped when it comes up).
    bool listed[2] = {false, false};
    double at[2] = {0, 0};
    uint32_t generation[2] = {0, 0};
  };
  // The MAC's next events, a binary heap, earliest first by (when, kind, node): a settling goes
  // before a start at the same time (its verdicts do not depend on what starts after it ended),
  // and of two events at one time of one kind the lower node's first.
  enum EventKind : int { kSettle = 0, kStep = 1 };
  struct Event {
    double when;
    int kind;
    int node;
    uint32_t generation;
    // std::push_heap keeps the greatest on top: the latest event is the "least".
    bool operator<(const Event& o) const {
      return std::tie(when, kind, node) > std::tie(o.when, o.kind, o.node);
    }
  };
  // Lists node's two events as its frames now say (after anything that changed them).
  void Reschedule(int node);
  // Drops the stale entries on top of events_: then its top (if any) is the next event.
  void SkipStale() const;

  NodeSecond& SecondOf(int node, double t);
  // Arrive after its Advance.
  void Place(double t, int src, int dst, uint32_t packet, uint64_t key, int bytes,
             unsigned carried);
  void Step(int node, double t);  // the node's head frame's event, due at t
  void Settle(int node);          // its oldest frame on the air is settled: the verdicts
  // One copy's verdict by what its receiver heard of the frame's transmission.
  void Judge(const Frame& f, const Copy& c);
  // A copy of frame f (queued, on the air or settled) arriving at t.
  void Join(Frame& f, double t, const Copy& c, bool settled);
  void Drop(Frame& f, double t);
  void ChargeBusy(long tx);
  // One copy's outcome in the pair books (and the user-data books if `user`), with the airtime
  // of the frame that carried it.
  void Tally(int src, int dst, double t, bool user, long PairBooks::*what, double airtime_s = 0);

  MacOptions options_;
  Air air_;
  Verdict verdict_;
  Rng rng_;
  std::vector<Node> nodes_;
  mutable std::vector<Event> events_;  // a heap (SkipStale pops stale entries, also when const)
  std::vector<std::map<long, NodeSecond>> node_books_;
  std::map<std::pair<int, int>, PairBooks> pair_books_, user_pair_books_;
  std::map<std::tuple<int, int, long>, PairBooks> pair_seconds_;
  double now_ = 0;
  long frames_ = 0, held_ = 0, flushed_ = 0, data_frames_ = 0, data_bytes_ = 0;
  long late_copies_ = 0;
  double max_spread_s_ = 0;
};

}  // namespace wildfire
