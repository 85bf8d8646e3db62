// The rows a station records beyond the team's states (common/io/run_writer.h
// writes them; the protocol's RowSink takes them), free running only.
#pragma once

namespace wildfire {

// The metrics columns only the free-running mode has, appended to the others.
struct FreeRunningColumns {
  int heard_components = 0;  // of the graph of links that delivered a state within comm.max_age_s
  double neighbor_age_mean_s = 0;  // age of the neighbour states the agents use [simulated s]
  double neighbor_age_max_s = 0;
  long overruns = 0;  // agent loops that missed their period so far
};

// A link that delivered a state younger than comm.max_age_s to `receiver` at a
// step: one row of heard.csv (free running).
struct HeardRow {
  int receiver = 0, sender = 0;
  double age_s = 0;  // the age of the sender's latest state the receiver holds [simulated s]
};

// One ordered pair of links.csv.
struct LinkRow {
  int receiver = 0, sender = 0;
  long sent_in_range = 0;  // states the sender sent while the receiver was within comm.range_m
  long heard = 0;          // of those, what the receiver's radio delivered
  double mean_age_s = 0;   // their age on arrival [simulated s]
};

}  // namespace wildfire
