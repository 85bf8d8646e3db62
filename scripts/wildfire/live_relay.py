#!/usr/bin/env python3
"""The live view of a network-lab run, on this host's loopback.

In the lab (run_swarm.sh --netns) the ground station lives in a network
namespace of its own (wf<D>-gs) on a bridge this namespace cannot reach, and
serves the live view on that namespace's loopback. This relay listens here, on
--listen:--port, and joins each connection to the station's 127.0.0.1:--port:
the socket toward the station is made inside the station's namespace (setns on
the connection's own thread; a socket keeps the namespace it was made in), so
no address, route or interface of either namespace changes.

  live_relay.py --listen 127.0.0.1 --port 8080 --netns wf42-gs

Bounded: at most --max-connections at once (more are closed at once), each
connection's two halves copied until either side closes. Needs root (setns).
"""
import argparse
import ctypes
import os
import selectors
import socket
import sys
import threading

CLONE_NEWNET = 0x40000000
_libc = ctypes.CDLL(None, use_errno=True)


def enter_netns(name):
    """Moves the calling thread into the named network namespace."""
    fd = os.open("/run/netns/" + name, os.O_RDONLY)
    try:
        if _libc.setns(fd, CLONE_NEWNET) != 0:
            err = ctypes.get_errno()
            raise OSError(err, "setns %s: %s" % (name, os.strerror(err)))
    finally:
        os.close(fd)


def pipe(a, b):
    """Copies both ways between sockets a and b until one closes."""
    sel = selectors.DefaultSelector()
    sel.register(a, selectors.EVENT_READ, b)
    sel.register(b, selectors.EVENT_READ, a)
    try:
        while True:
            for key, _ in sel.select():
                data = key.fileobj.recv(65536)
                if not data:
                    return
                key.data.sendall(data)
    except OSError:
        return
    finally:
        sel.close()


def serve(conn, netns, port, slots):
    try:
        enter_netns(netns)
        with socket.create_connection(("127.0.0.1", port), timeout=5) as up:
            up.settimeout(None)
            pipe(conn, up)
    except OSError as e:
        print("live_relay: %s" % e, file=sys.stderr, flush=True)
    finally:
        conn.close()
        slots.release()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--listen", default="127.0.0.1")
    ap.add_argument("--port", type=int, required=True)
    ap.add_argument("--netns", required=True, help="the station's namespace (wf<D>-gs)")
    ap.add_argument("--max-connections", type=int, default=16)
    a = ap.parse_args(argv)
    if not os.path.exists("/run/netns/" + a.netns):
        print("live_relay: no network namespace %s" % a.netns, file=sys.stderr)
        return 2
    srv = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    srv.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        srv.bind((a.listen, a.port))
    except OSError as e:
        print("live_relay: cannot listen on %s:%d (%s)" % (a.listen, a.port, e.strerror),
              file=sys.stderr)
        return 2
    srv.listen(16)
    print("live_relay: %s:%d -> %s 127.0.0.1:%d" % (a.listen, a.port, a.netns, a.port), flush=True)
    slots = threading.BoundedSemaphore(a.max_connections)
    while True:
        conn, _ = srv.accept()
        if not slots.acquire(blocking=False):
            conn.close()
            continue
        threading.Thread(target=serve, args=(conn, a.netns, a.port, slots), daemon=True).start()


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        sys.exit(130)
