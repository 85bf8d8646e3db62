#!/usr/bin/python3
"""The network lab's plan of names and addresses: the one place it is written.

Lab L (a number in [0, 255]; run_swarm.sh --netns uses the DDS domain) is the subnet
198.18.L.0/24 of 198.18.0.0/15, the range reserved for benchmarking (RFC 2544): nothing in it
is routed off the machine. Each node is a network namespace wf<L>-<node>:

  node            namespace     address
  fire server     wf<L>-fs      198.18.L.1
  ground station  wf<L>-gs      198.18.L.2
  watcher         wf<L>-w       198.18.L.3     a clean node for an observer (a DDS tool)
  agent i         wf<L>-a<i>    198.18.L.(128 + i), i in [0, 126]
  the bridge      wf<L>-br      (no address: it only forwards)

The agents are the upper half, 198.18.L.128/25, so that "between agents" is one prefix.

Who reads it: scripts/netlab.sh (`eval "$(lab.py shell)"`, the constants below), the run plan
(scripts/wildfire/run_plan.py) and the lab's controller (scripts/lab_control.py), which also
take the bridge's nftables statements for a partition from here.

Command line:
  lab.py shell                       the plan's constants as shell assignments
  lab.py cut LAB 'A,B,..;C,D,..'     the bridge's statement that cuts the groups apart
  lab.py heal LAB                    the statement that heals every cut
"""
import re
import sys

PREFIX = "198.18"  # + ".L.host"
NET = "198.18.0.0/15"
HOSTS = {"fs": 1, "gs": 2, "watch": 3}
NAMES = {"fs": "fs", "gs": "gs", "watch": "w"}
AGENT_BASE = 128
MAX_AGENTS = 127
# The programs' roles (processes.txt, logs) as the lab's nodes.
NODE_OF_ROLE = {"fire_server": "fs", "ground_station": "gs", "uav_agent": "agent"}


class LabError(ValueError):
    """A lab number, a role or an agent id outside the plan; the message says which."""


def check_lab(lab):
    if not 0 <= lab <= 255:
        raise LabError("LAB = %d: must be a number in [0, 255]" % lab)
    return lab


def check_agent(uav):
    if not 0 <= uav < MAX_AGENTS:
        raise LabError("agent id %d: must be in [0, %d]" % (uav, MAX_AGENTS - 1))
    return uav


def node(role):
    """The lab's node of a program's role (fire_server, ground_station, uav_agent) or a node
    name itself (fs, gs, watch, agent)."""
    n = NODE_OF_ROLE.get(role, role)
    if n not in HOSTS and n != "agent":
        raise LabError("role '%s': must be fs, gs, agent or watch" % role)
    return n


def namespace(lab, role, uav=0):
    n = node(role)
    check_lab(lab)
    return "wf%d-a%d" % (lab, check_agent(uav)) if n == "agent" else "wf%d-%s" % (lab, NAMES[n])


def bridge(lab):
    return "wf%d-br" % check_lab(lab)


def prefix(lab):
    """All of the lab's namespaces are named so (supervisor.lab_exists, netlab.sh down)."""
    return "wf%d-" % lab


def address(lab, role, uav=0):
    n = node(role)
    host = AGENT_BASE + check_agent(uav) if n == "agent" else HOSTS[n]
    return "%s.%d.%d" % (PREFIX, check_lab(lab), host)


def subnet(lab):
    return "%s.%d.0/24" % (PREFIX, check_lab(lab))


def agent_of(addr):
    """The agent id of a lab address, None for the fire server, station or watcher."""
    host = int(addr.rsplit(".", 1)[1])
    return host - AGENT_BASE if host >= AGENT_BASE else None


def parse_groups(spec):
    """'0,1;2,3' (or '0,1|2,3') as [[0, 1], [2, 3]]."""
    if not re.fullmatch(r"[0-9,]+([;|][0-9,]+)+", spec):
        raise LabError("cut: groups '%s': must be like '0,1,2;3,4'" % spec)
    groups = [[int(i) for i in g.split(",") if i] for g in re.split(r"[;|]", spec)]
    for i in (i for g in groups for i in g):
        if i >= MAX_AGENTS:
            raise LabError("cut: agent id %d: must be in [0, %d]" % (i, MAX_AGENTS - 1))
    return groups


def cut_statement(lab, groups):
    """The bridge drops every frame between two groups, both ways: one set, one statement, so
    a cut takes effect everywhere at one moment."""
    elems = ["%s . %s" % (address(lab, "agent", i), address(lab, "agent", j))
             for g, a in enumerate(groups) for h, b in enumerate(groups) if g != h
             for i in a for j in b]
    return "add element bridge wildfire cut { %s }" % ", ".join(elems)


def heal_statement():
    return "flush set bridge wildfire cut"


def shell():
    return "\n".join((
        "LAB_PREFIX=%s" % PREFIX, "LAB_NET=%s" % NET,
        "LAB_FS=%d LAB_GS=%d LAB_WATCH=%d" % (HOSTS["fs"], HOSTS["gs"], HOSTS["watch"]),
        "LAB_AGENT_BASE=%d LAB_MAX_AGENTS=%d" % (AGENT_BASE, MAX_AGENTS)))


def main(argv):
    try:
        if argv == ["shell"]:
            print(shell())
        elif len(argv) == 3 and argv[0] == "cut":
            print(cut_statement(check_lab(int(argv[1])), parse_groups(argv[2])))
        elif len(argv) == 2 and argv[0] == "heal":
            check_lab(int(argv[1]))
            print(heal_statement())
        else:
            print("usage: lab.py shell | cut LAB GROUPS | heal LAB", file=sys.stderr)
            return 2
    except (LabError, ValueError) as e:
        print("netlab: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
