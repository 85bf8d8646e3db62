// The protocol's timing rules, in one place. Defaults are for this project's
// 2-core reference machine; every process prints its values with --help.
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
  // The clock never runs more than this many steps ahead of the ground
  // station's last recorded step (so the station never loses a sample it needs).
  int station_window_steps = 200;
  // A station that blocks the clock and has sent no status for this long is no
  // longer waited for (its process is gone); the run goes on without it.
  double station_timeout_s = 10.0;
  // The radio and the clock's copy of the states may travel best-effort: a
  // member whose state has not arrived this long after its radio gets the radio
  // again, and an agent that heard no new radio this long after its state sends
  // it again (duplicates are ignored).
  double resend_s = 0.05;
  // A joining agent repeats its join request this often until admitted.
  double join_repeat_s = 0.5;
  // An agent whose id another process flies gives up after this long.
  double claim_timeout_s = 10.0;
  // An agent or station that hears nothing from the clock this long stops:
  // the fire server is gone.
  double clock_silence_s = 60.0;

  double StartupSeconds(int team_size) const {
    return startup_s >= 0 ? startup_s : 30.0 + 0.3 * team_size;
  }
};

}  // namespace wildfire
