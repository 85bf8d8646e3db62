"""A long-lived nftables session in a namespace, for the lab's controller (lab_control.py:
its radio, schedule and books share one): a statement takes effect in milliseconds, with nothing spawned per
statement.

`nft -i` keeps every line it is given in its line editor's history for as long as it runs
(Debian 12's nft 1.0.6 is built with libedit, which skips only a line equal to the one
before): about 190 bytes a command, measured, so a session that lists the bridge's counters
every second grew by 1.2 MB in an hour (scripts/soak.sh) and would grow without end. A
session is therefore replaced, between two commands, once it has run `recycle_every` of
them: its memory stays bounded, at the cost of one nft start-up (a few ms) per that many
commands. And at its start an interactive nft reads, at its exit it writes, the whole
history in $HOME/.nft.history: every lab run on a machine added its lines to root's file
(54 551 lines, 3.5 MB, read into every new session), so a session runs with HOME at
/nonexistent (Debian's home of no one: nothing read, nothing written).
"""
import os
import subprocess

RECYCLE_EVERY = 1000
NO_HOME = "/nonexistent"


class NftSessionError(RuntimeError):
    """The session's nft ended before it answered (its namespace was removed, nft is missing)."""


class NftSession:
    """`nft -i` in network namespace `netns` (None: this one), or `cmd` in its place (tests)."""

    def __init__(self, netns=None, cmd=None, recycle_every=RECYCLE_EVERY):
        if cmd is None:
            cmd = (["ip", "netns", "exec", netns] if netns else []) + ["nft", "-i"]
        self.cmd = list(cmd)
        self.recycle_every = recycle_every
        self.started = 0  # sessions started so far
        self.proc = None
        self.commands = 0  # commands run by the current session
        self._start()  # beforehand: the first command waits for no start-up

    def run(self, text):
        """Writes `text` (one or more lines) and returns the session's output up to and with
        the first line that is a lone closing brace: end `text` with a listing (for example
        `list set bridge wildfire cut`) and its brace says every line before it is done."""
        if self.proc is not None and self.commands >= self.recycle_every:
            self._stop()
        if self.proc is None:
            self._start()
        self.proc.stdin.write(text.rstrip("\n") + "\n")
        self.proc.stdin.flush()
        self.commands += text.rstrip("\n").count("\n") + 1
        out = []
        for line in self.proc.stdout:
            out.append(line)
            if line.rstrip() == "}":
                break
        else:
            raise NftSessionError("nft session ended (exit %s) after: %s" % (self.proc.wait(), "".join(out)[-300:]))
        return "".join(out)

    def pid(self):
        return self.proc.pid if self.proc is not None else None

    def close(self):
        if self.proc is not None:
            self._stop()

    def _start(self):
        # Its own session: a signal to its owner's process group (run_swarm.sh stopping the
        # lab's controller) must leave the owner its last statements; the owner gone, nft reads
        # the end of its stdin and exits.
        self.proc = subprocess.Popen(self.cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, text=True, bufsize=1,
                                     env=dict(os.environ, HOME=NO_HOME), start_new_session=True)
        self.started += 1
        self.commands = 0

    def _stop(self):
        self.proc.stdin.close()
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self.proc.stdout.close()
        self.proc = None
