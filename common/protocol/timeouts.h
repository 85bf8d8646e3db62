// The protocol's timing rules, in one place: every wait, repeat and give-up
// time of both modes is a field here. Defaults are for this project's 2-core
// reference machine; every process takes the same timing flags (TimingFlags)
// and prints their values with --help.
#pragma once

namespace wildfire {

struct ProtocolTimeouts {
  // A roster member whose state of step k + 1 has not arrived this long after
  // tick k was sent is dropped from the roster (once; it may rejoin).
  double deadline_s = 1.0;
  // During the first startup_grace_steps steps after the start, and after a
  // member's admission, its deadline is startup_deadline_s: processes that have
  // just started page in code and data and compete for the cores.
  double startup_deadline_s = 10.0;
  int startup_grace_steps = 50;
  // A member that holds its radio but not yet every tile of the frame it names
  // says so every view_wait_notice_s; each notice moves its deadline to
  // deadline_s after it, up to view_wait_s after the tick. A frame the network
  // is still repairing (a lost fragment waits for the tile writer's heartbeat)
  // must not make a healthy agent look dead; an agent that stops saying so
  // is dropped deadline_s after its last notice.
  double view_wait_notice_s = 0.25;
  double view_wait_s = 10.0;
  // Longest wait before step 0 for every process to be ready (joined, and its
  // readers matched); then the run starts with the ready ones and names the rest.
  // Negative: 30 s + 0.3 s per agent.
  double startup_s = -1.0;
  // How often a clock that waits for the start checks who is ready.
  double startup_poll_s = 0.05;
  // The clock never runs more than this many steps ahead of the ground
  // station's last recorded step (so the station never loses a sample it needs).
  int station_window_steps = 200;
  // A station that blocks the clock and has sent no status for this long is no
  // longer waited for (its process is gone); the run goes on without it. At
  // the end the clock's process waits this long for the station's last row.
  double station_timeout_s = 10.0;
  // A station sends its status at least this often, changed or not.
  double status_heartbeat_s = 1.0;
  // A step the station cannot complete (a frame or a member's state missing)
  // is reported every record_report_s and fails the run after record_timeout_s:
  // a row computed on anything else would be silently wrong.
  double record_report_s = 5.0;
  double record_timeout_s = 30.0;
  // The radio and the clock's copy of the states may travel best-effort: a
  // member whose state has not arrived this long after its radio gets the radio
  // again, and an agent that heard no new radio this long after its state sends
  // it again (duplicates are ignored).
  double resend_s = 0.05;
  // A lockstep agent that has heard nothing for this long sends its last state
  // again (a clock that dropped it then says so again).
  double nudge_s = 1.0;
  // A joining agent repeats its join request this often until admitted; a
  // claim not repeated for claim_silent_s is gone (its writer died or was replaced).
  double join_repeat_s = 0.5;
  double claim_silent_s = 2.0;
  // An agent whose id another process flies gives up after this long.
  double claim_timeout_s = 10.0;
  // An agent or station that hears nothing from the clock this long stops:
  // the fire server is gone. Before its first tick, the start-up time is added.
  double clock_silence_s = 60.0;
  // A secured participant whose endpoints have not all matched this long after
  // it was created, still waiting for the start, is replaced (DiscoveryWatchdog).
  // Negative: 5 s + 0.25 s per agent.
  double discovery_s = -1.0;
  // A process waits at most this long between two polls of its role, and at
  // most flush_s at the end for its last samples to be acknowledged.
  double max_wait_s = 0.5;
  double flush_s = 5.0;
  // A free-running role that is not running (before the start, after the end)
  // asks to be polled again this long after.
  double idle_poll_s = 1.0;
  // After the run, a session feeds its role for its last samples in waits this long.
  double settle_poll_s = 0.1;
  // A station that recorded the last step waits this long for the clock to hear so.
  double final_flush_s = 2.0;
  // A process whose run is over exits this long after, even if the DDS teardown hangs.
  double teardown_s = 10.0;

  double StartupSeconds(int team_size) const {
    return startup_s >= 0 ? startup_s : 30.0 + 0.3 * team_size;
  }
  // How long an agent or station may hear no clock: `heard` whether it ever did.
  double ClockSilenceSeconds(bool heard, int team_size) const {
    return heard ? clock_silence_s : StartupSeconds(team_size) + clock_silence_s;
  }
  double DiscoverySeconds(int team_size) const {
    return discovery_s >= 0 ? discovery_s : 5.0 + 0.25 * team_size;
  }
};

}  // namespace wildfire
