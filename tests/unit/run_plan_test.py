"""The run plan (scripts/wildfire/run_plan.py) and the lab's plan of names and addresses
(scripts/wildfire/lab.py), from the program's own --dump-config --json; nothing is started.

1. run_swarm.sh's command line: flags, values, and the one line for each bad one.
2. The processes of a run: start order, the flags every process shares, each one's own, and in
   the lab its namespace and address; the checks the programs make before anything starts.
3. The refusals that need the scenario: a network: section without --netns, a distance radio in
   lockstep, a channel in free running without the lab, a lab of more than 127 agents.
4. The lab's plan: addresses, namespaces, the partition statement (netlab.sh prints the same).
5. The lab controller's reading of the dump: the distance radio's range resolved.
6. --launcher srun: the fire server and the station on the first node, the agents over the
   others, each on its node's address; what srun refuses.
"""
import json
import os
import subprocess

import pytest

from conftest import BIN, ROOT
from wildfire import lab
from wildfire.run_plan import Options, Plan, PlanError

SIM = os.path.join(BIN, "wildfire_sim")


def dump(*args):
    return json.loads(subprocess.run([SIM] + list(args) + ["--dump-config", "--json"],
                                     capture_output=True, text=True, check=True).stdout)


def plan(argv, doc=None, domain=42):
    opts = Options.parse(argv)
    return Plan(opts, doc or dump(*opts.scenario_args()), domain, "/b", "/o")


# 1. The command line.

def test_flags_and_values():
    o = Options.parse(["--uavs", "4", "--realtime", "--speed", "5", "--netns", "--quiet"])
    assert (o.uavs, o.realtime, o.speed, o.netns, o.quiet, o.secure) == ("4", True, "5", True,
                                                                         True, False)
    assert o.scenario_args() == ["--uavs", "4"]
    assert Options.parse(["--help", "--bogus"]).help  # --help wins, as it did in the shell


@pytest.mark.parametrize("argv,message", [
    (["--bogus"], "unknown argument '--bogus' (see --help)"),
    (["--uavs"], "--uavs needs a value (see --help)"),
    (["--uavs", "-3"], "--uavs = -3: must be a non-negative integer"),
    (["--domain", "٣"], "--domain = ٣: must be a non-negative integer"),
])
def test_bad_command_lines(argv, message):
    with pytest.raises(PlanError) as e:
        Options.parse(argv)
    assert str(e.value) == message


@pytest.mark.parametrize("argv,message", [
    (["--keystore", "k"], "--keystore takes effect only with --secure"),
    (["--speed", "3"], "--speed takes effect only with --realtime"),
    (["--interest", "none"], "--interest takes effect only with --realtime"),
    (["--realtime", "--pace", "3"], "--pace is for lockstep (free running: --speed)"),
    (["--realtime", "--interest", "all"], "--interest all: must be range or none"),
    (["--transport", "tcp"], "--transport tcp: must be shm or udp"),
    (["--netns", "--transport", "shm"], "--netns runs Fast DDS over UDPv4 only (no --transport shm)"),
    (["--discovery", "mdns"], "--discovery = mdns: must be server or simple"),
    (["--live-hold"], "--live-hold needs --live PORT"),
    (["--live-bind", "0.0.0.0"], "--live-bind needs --live PORT"),
    (["--realtime", "--peer-multicast", "239.0.0.1"],
     "--peer-multicast 239.0.0.1: must be an IPv4 address in 239.255.0.0/16"),
    (["--realtime", "--peer-multicast", "239.255.0.256"],
     "--peer-multicast 239.255.0.256: must be an IPv4 address in 239.255.0.0/16"),
    (["--peer-multicast", "239.255.0.1"], "--peer-multicast takes effect only with --realtime "
     "(lockstep's states go through the fire server's radio)"),
    (["--realtime", "--peer-multicast", "239.255.0.1", "--transport", "shm"],
     "--peer-multicast runs over UDPv4 (no --transport shm)"),
    (["--realtime", "--peer-multicast", "239.255.0.1", "--netns"],
     "--peer-multicast is for one host's loopback (not with --netns: the lab's radio and books "
     "decide per unicast copy)"),
])
def test_bad_combinations(argv, message):
    with pytest.raises(PlanError) as e:
        plan(argv)
    assert str(e.value) == message


# 2. The processes.

def test_lockstep_processes():
    p = plan(["--uavs", "3", "--steps", "50", "--pace", "20", "--deadline-ms", "500"])
    procs = p.processes()
    assert [(q.role, q.uav, q.netns) for q in procs] == [
        ("fire_server", 0, None), ("ground_station", 0, None), ("uav_agent", 0, None),
        ("uav_agent", 1, None), ("uav_agent", 2, None)]
    common = ["--uavs", "3", "--steps", "50", "--domain", "42", "--deadline-ms", "500"]
    assert procs[0].argv == ["/b/fire_server"] + common + ["--pace", "20"]
    assert procs[1].argv == ["/b/ground_station"] + common + ["--out", "/o"]
    assert procs[4].argv == ["/b/uav_agent"] + common + ["--id", "2"]
    assert [q.name for q in procs[:3]] == ["fire_server_0", "ground_station_0", "uav_agent_0"]
    assert p.memory_cap_mib() == 768 + 4 * 3
    assert [argv[-1] for _, argv in p.checks()] == ["--check"] * 3


def test_peer_multicast_goes_to_the_agents_alone():
    p = plan(["--uavs", "2", "--realtime", "--peer-multicast", "239.255.0.7"])
    procs = p.processes()
    for q in procs:
        assert ("--peer-multicast" in q.argv) == (q.role == "uav_agent"), (q.role, q.argv)
    agent = procs[-1].argv
    assert agent[agent.index("--peer-multicast") + 1] == "239.255.0.7"


def test_lab_processes_listen_on_their_addresses():
    p = plan(["--uavs", "2", "--netns", "--realtime", "--interest", "none", "--live", "8123",
              "--live-bind", "0.0.0.0"], domain=7)
    fs, gs, a0, a1 = p.processes()
    assert (fs.netns, gs.netns, a1.netns) == ("wf7-fs", "wf7-gs", "wf7-a1")
    assert fs.argv[-4:] == ["--discovery", "198.18.7.1", "--interface", "198.18.7.1"]
    assert a1.argv[-6:] == ["--discovery", "198.18.7.1", "--interface", "198.18.7.129",
                            "--id", "1"]
    assert "--transport" in fs.argv and fs.argv[fs.argv.index("--transport") + 1] == "udp"
    assert a0.argv[a0.argv.index("--interest") + 1] == "none"
    # In the lab the station listens on its own loopback (a relay serves the address asked),
    # but its check still tests that address.
    assert "--live-bind" not in gs.argv and gs.argv[-2:] == ["--live", "8123"]
    station_check = dict(p.checks())["ground_station"]
    assert station_check[-5:] == ["--live", "8123", "--live-bind", "0.0.0.0", "--check"]
    relay = p.live_relay("/r")
    assert relay[-6:] == ["--listen", "0.0.0.0", "--port", "8123", "--netns", "wf7-gs"]
    simple = plan(["--uavs", "2", "--netns", "--discovery", "simple"], domain=7).processes()
    fs = simple[0].argv
    assert fs.count("--discovery") == 1 and fs[fs.index("--discovery") + 1] == "simple"
    assert simple[2].argv[-3:] == ["198.18.7.128", "--id", "0"]


def test_keystore_is_passed_to_every_process():
    p = plan(["--uavs", "1", "--secure"])
    p.keystore = "/k"
    for q in p.processes():
        assert q.argv[q.argv.index("--secure") + 1:q.argv.index("--secure") + 3] == [
            "--keystore", "/k"]


# 3. Refusals that need the scenario.

def test_network_section_needs_the_lab(tmp_path):
    cfg = tmp_path / "net.yaml"
    cfg.write_text("network:\n  loss: 0.1\n  partitions: [{from_s: 1.5, until_s: 20, "
                   "groups: [[0, 1], [2]]}]\nteam: {uavs: 3}\n")
    with pytest.raises(PlanError) as e:
        plan(["--config", str(cfg)])
    assert str(e.value) == (
        "the scenario's network: section (loss 0.1, rate_kbit 0.0, delay_ms 0.0, jitter_ms 0.0, "
        "scope agents, radio fixed, partitions 1.5/20.0/0,1|2) takes effect only with --netns "
        "(lockstep runs network.radio and network.partitions alone in software)")
    assert plan(["--config", str(cfg), "--netns"]).opts.netns


def test_lockstep_runs_the_distance_radio_and_the_partitions_in_software(tmp_path):
    cfg = tmp_path / "soft.yaml"
    cfg.write_text("network:\n  loss: 0.1\n  radio: {model: distance}\n  partitions: [{from_s: 1, "
                   "until_s: 2, groups: [[0], [1]]}]\nteam: {uavs: 3}\n")
    assert not plan(["--config", str(cfg)]).opts.netns  # network.loss: the radio's at 0 m
    with pytest.raises(PlanError) as e:
        plan(["--config", str(cfg), "--realtime"])
    assert str(e.value).endswith("takes effect only with --netns")
    cfg.write_text("network:\n  delay_ms: 5\n  radio: {model: distance}\n")
    with pytest.raises(PlanError) as e:  # real packets' delay: the lab's alone
        plan(["--config", str(cfg)])
    assert "takes effect only with --netns (lockstep" in str(e.value)


def test_distance_radio_needs_free_running(tmp_path):
    cfg = tmp_path / "radio.yaml"
    cfg.write_text("network: {radio: {model: distance}}\n")
    with pytest.raises(PlanError) as e:
        plan(["--config", str(cfg), "--netns"])
    assert str(e.value).startswith("network.radio.model = distance needs --realtime")
    p = plan(["--config", str(cfg), "--netns", "--realtime"])
    assert p.needs_start_positions()
    assert p.start_positions_run("/s")[-6:] == ["--steps", "1", "--out", "/s", "--no-plots",
                                                "--quiet"]


def test_the_channel_in_free_running_is_the_lab_s(tmp_path):
    cfg = tmp_path / "channel.yaml"
    cfg.write_text("network: {radio: {channel: {mac: aloha, rate_mbps: 0.5}}}\n")
    (tmp_path / "fast.yaml").write_text("network: {radio: {channel: {mac: csma}}}\n")
    assert not plan(["--config", str(cfg)]).opts.netns  # lockstep: the clock's channel
    with pytest.raises(PlanError) as e:
        plan(["--config", str(cfg), "--realtime"])
    assert str(e.value).startswith("network.radio.channel.mac = aloha: free running has the "
                                   "shared channel in the network lab only (--netns")
    p = plan(["--config", str(cfg), "--realtime", "--netns", "--speed", "4"])
    assert p.needs_start_positions()  # the medium starts from the team's positions
    argv = p.lab_control("/r", "/s/uavs.csv")
    assert argv[argv.index("--bin") + 1] == "/b" and argv[argv.index("--speed") + 1] == "4"
    with pytest.raises(PlanError) as e:  # free running's default speed is 10
        plan(["--config", str(tmp_path / "fast.yaml"), "--realtime", "--netns"])
    assert str(e.value).startswith("--speed 10: a beacon")
    with pytest.raises(PlanError) as e:  # a 128-byte beacon at 0.5 Mbit/s: 2 068 us of air
        plan(["--config", str(cfg), "--realtime", "--netns", "--speed", "40"])
    assert str(e.value).startswith("--speed 40: a beacon (network.radio.channel.beacon_bytes = "
                                   "128) at rate_mbps = 0.5 would be on the air 51.7 us of wall "
                                   "time, below the lab medium's resolution of 100 us")
    cfg.write_text("network: {delay_ms: 5, radio: {channel: {mac: csma, rate_mbps: 1}}}\n")
    with pytest.raises(PlanError) as e:  # the delay stage and the medium share the hook
        plan(["--config", str(cfg), "--realtime", "--netns"])
    assert "does not run with network.delay_ms" in str(e.value)


def test_the_lab_holds_127_agents():
    with pytest.raises(PlanError) as e:
        plan(["--uavs", "128", "--netns"])
    assert str(e.value) == "--netns: team.uavs = 128: the lab holds at most 127 agents"
    assert len(plan(["--uavs", "127", "--netns"]).processes()) == 129


# 4. The lab's plan.

def test_lab_addresses_and_namespaces():
    assert [lab.address(3, r) for r in ("fire_server", "ground_station", "watch")] == [
        "198.18.3.1", "198.18.3.2", "198.18.3.3"]
    assert lab.address(3, "uav_agent", 126) == "198.18.3.254"
    assert lab.namespace(3, "agent", 5) == "wf3-a5" and lab.namespace(3, "watch") == "wf3-w"
    assert lab.agent_of("198.18.3.130") == 2 and lab.agent_of("198.18.3.2") is None
    for bad in (lambda: lab.address(3, "agent", 127), lambda: lab.address(256, "fs"),
                lambda: lab.namespace(3, "tower")):
        with pytest.raises(lab.LabError):
            bad()


def test_partition_statement_is_netlab_s():
    stmt = lab.cut_statement(5, lab.parse_groups("0,1;2"))
    assert stmt == ("add element bridge wildfire cut { 198.18.5.128 . 198.18.5.130, "
                    "198.18.5.129 . 198.18.5.130, 198.18.5.130 . 198.18.5.128, "
                    "198.18.5.130 . 198.18.5.129 }")
    with pytest.raises(lab.LabError, match="cut: agent id 200"):
        lab.parse_groups("0,200;1")
    with pytest.raises(lab.LabError, match="must be like"):
        lab.parse_groups("0,1")
    p = subprocess.run([os.path.join(ROOT, "scripts", "wildfire", "lab.py"), "cut", "5", "0,1;2"],
                       capture_output=True, text=True)
    assert p.returncode == 0 and p.stdout.strip() == stmt


# 5. The controller's reading of the dump.

def lab_control():
    """scripts/lab_control.py as a module (it is a script, not a package's)."""
    import importlib.util
    spec = importlib.util.spec_from_file_location(
        "lab_control", os.path.join(ROOT, "scripts", "lab_control.py"))
    control = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(control)
    return control


def test_controller_resolves_the_radio(tmp_path):
    control = lab_control()
    fixed = tmp_path / "fixed.json"
    fixed.write_text(json.dumps(dump()))
    assert control.distance_radio(dump(), str(fixed), BIN) is None
    # The distance radio: p(d) as the C++ link model computes it (the formula is only there),
    # read from wildfire_sim --radio-table and interpolated.
    cfg = tmp_path / "radio.yaml"
    cfg.write_text("comm: {range_m: 80}\n"
                   "network: {loss: 0.1, radio: {model: distance, exponent: 3}}\n")
    doc = dump("--config", str(cfg))
    path = tmp_path / "radio.json"
    path.write_text(json.dumps(doc))
    radio = control.distance_radio(doc, str(path), BIN)
    assert radio.range_m == 80.0
    for d in (0.0, 0.013, 17.3, 40.0, 79.99, 80.0):
        assert radio.p(d) == pytest.approx(0.1 + 0.5 * (d / 80) ** 3, abs=1e-6), d
    assert radio.p(80.01) == 1.0
    assert control.level(40.0, 0.1, radio) == 33  # p = 0.1625: 32.5 levels, rounded up
    assert control.level(81.0, 0.1, radio) == control.LEVELS
    with pytest.raises(ValueError, match="not distance"):
        control.distance_radio({"network": {"radio": {"model": "distance"}}}, str(fixed), BIN)


def test_controller_keeps_a_lost_uavs_last_position(tmp_path):
    control = lab_control()
    csv_path = tmp_path / "uavs.csv"
    csv_path.write_text("step,uav_id,x_m,y_m,z_m\n1,0,1,0,10\n1,1,2,0,10\n1,2,3,0,10\n")
    pos = control.Positions(str(csv_path), 3)
    pos.poll()
    assert pos.take_fresh() and pos.step == 1 and sorted(pos.pos) == [0, 1, 2]
    # UAV 1 is lost from step 2 on: steps 2 and 3 complete when the next begins, and it keeps
    # where it was last seen (the medium takes only the whole team's positions).
    with open(csv_path, "a") as f:
        f.write("2,0,5,0,10\n2,2,6,0,10\n3,0,7,0,10\n3,2,8,0,10\n4,0,9,0,10\n")
    pos.poll()
    assert pos.take_fresh() and pos.step == 3
    assert pos.pos == {0: (7.0, 0.0, 10.0), 1: (2.0, 0.0, 10.0), 2: (8.0, 0.0, 10.0)}
    with open(csv_path, "a") as f:  # back at step 4
        f.write("4,1,4,4,10\n4,2,9,1,10\n")
    pos.poll()
    assert pos.step == 4 and pos.pos[1] == (4.0, 4.0, 10.0)


def test_the_mediums_fold_window_is_half_a_step_of_wall_time_at_least_50_ms():
    control = lab_control()
    assert control.fold_wall_us(0.1, 2) == 50000  # the tests' speed: the medium's default
    assert control.fold_wall_us(0.1, 10) == 50000
    assert control.fold_wall_us(0.1, 0.5) == 100000
    assert control.fold_wall_us(0.1, 0.25) == 200000


# 6. --launcher srun: the processes over an allocation's nodes.

def test_srun_places_the_team_over_the_nodes():
    nodes = [("n0", "10.0.0.1"), ("n1", "10.0.0.2"), ("n2", "10.0.0.3")]
    opts = Options.parse(["--uavs", "5", "--launcher", "srun"])
    p = Plan(opts, dump("--uavs", "5"), 42, "/b", "/o", nodes)
    procs = p.processes()
    assert [(q.role, q.uav, q.node) for q in procs] == [
        ("fire_server", 0, "n0"), ("ground_station", 0, "n0"), ("uav_agent", 0, "n1"),
        ("uav_agent", 1, "n2"), ("uav_agent", 2, "n1"), ("uav_agent", 3, "n2"),
        ("uav_agent", 4, "n1")]
    a3 = procs[5].argv
    assert a3[-6:] == ["--discovery", "10.0.0.1", "--interface", "10.0.0.3", "--id", "3"]
    assert a3[a3.index("--transport") + 1] == "udp"
    one = Plan(opts, dump("--uavs", "5"), 42, "/b", "/o", nodes[:1]).processes()
    assert {q.node for q in one} == {"n0"}  # one node: everything on it


@pytest.mark.parametrize("argv,message", [
    (["--launcher", "ssh"], "--launcher ssh: must be local or srun"),
    (["--launcher", "srun", "--netns"], "--launcher srun: --netns is for one machine"),
    (["--launcher", "srun", "--live", "8080"], "--launcher srun: --live is for one machine"),
    (["--launcher", "srun", "--transport", "shm"], "--launcher srun runs Fast DDS over UDPv4"),
])
def test_srun_refusals(argv, message):
    with pytest.raises(PlanError) as e:
        Plan(Options.parse(argv), dump(), 42, "/b", "/o", [("n0", "10.0.0.1")])
    assert str(e.value).startswith(message)
    with pytest.raises(PlanError, match="inside an allocation"):
        Plan(Options.parse(["--launcher", "srun"]), dump(), 42, "/b", "/o", [])
