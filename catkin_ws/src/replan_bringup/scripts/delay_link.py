#!/usr/bin/python3
"""A point-to-point IP link between this network namespace and another one, with a fixed one-way delay in each
direction: what `tc qdisc ... netem delay` gives on a veth pair, for kernels without the netem qdisc.

Two TUN devices, one per namespace; every packet read from one is written to the other `delay` seconds later.
The devices disappear when this process exits. Needs root (CAP_NET_ADMIN, setns).

  delay_link.py --netns NAME --local 10.213.0.1 --remote 10.213.0.2 --delay 0.020 [--ready FILE]

--ready: a file written once both ends are up (for whoever waits on the link).
"""
import argparse
import ctypes
import fcntl
import heapq
import os
import selectors
import signal
import struct
import subprocess
import sys
import time

TUNSETIFF = 0x400454CA
IFF_TUN = 0x0001
IFF_NO_PI = 0x1000
CLONE_NEWNET = 0x40000000


def open_tun(name):
    fd = os.open("/dev/net/tun", os.O_RDWR | os.O_NONBLOCK)
    fcntl.ioctl(fd, TUNSETIFF, struct.pack("16sH22x", name.encode(), IFF_TUN | IFF_NO_PI))
    return fd


def ip(*args):
    subprocess.check_call(["ip"] + list(args))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--netns", required=True)
    parser.add_argument("--local", required=True, help="address of this end (this namespace)")
    parser.add_argument("--remote", required=True, help="address of the far end (in --netns)")
    parser.add_argument("--delay", type=float, default=0.020, help="s, one way, each direction")
    parser.add_argument("--name", default="rpdl%d" % (os.getpid() % 100000))
    parser.add_argument("--ready", default="")
    args = parser.parse_args()
    if not 0.0 <= args.delay <= 5.0:
        parser.error("--delay must be in [0, 5] s")
    libc = ctypes.CDLL(None, use_errno=True)

    near = open_tun(args.name + "a")
    ip("addr", "add", args.local, "peer", args.remote, "dev", args.name + "a")
    ip("link", "set", args.name + "a", "up")
    ns_fd = os.open("/var/run/netns/" + args.netns, os.O_RDONLY)
    if libc.setns(ns_fd, CLONE_NEWNET) != 0:
        sys.exit("delay_link: setns(%s): %s" % (args.netns, os.strerror(ctypes.get_errno())))
    os.close(ns_fd)
    far = open_tun(args.name + "b")  # created in --netns: this process is in it now
    ip("addr", "add", args.remote, "peer", args.local, "dev", args.name + "b")
    ip("link", "set", args.name + "b", "up")
    ip("link", "set", "lo", "up")
    print("delay_link: %s (%s) <-> %s (%s in %s), %.1f ms each way" % (args.name + "a", args.local, args.name + "b",
                                                                       args.remote, args.netns, 1e3 * args.delay),
          flush=True)
    if args.ready:
        with open(args.ready, "w") as f:
            f.write("up\n")

    running = [True]
    signal.signal(signal.SIGTERM, lambda *_: running.__setitem__(0, False))
    signal.signal(signal.SIGINT, lambda *_: running.__setitem__(0, False))
    sel = selectors.DefaultSelector()
    sel.register(near, selectors.EVENT_READ, far)
    sel.register(far, selectors.EVENT_READ, near)
    queue = []  # (due, sequence, destination fd, packet)
    sequence = 0
    while running[0]:
        timeout = max(0.0, queue[0][0] - time.monotonic()) if queue else 0.5
        for key, _ in sel.select(timeout):
            while True:
                try:
                    packet = os.read(key.fd, 65536)
                except BlockingIOError:
                    break
                sequence += 1
                heapq.heappush(queue, (time.monotonic() + args.delay, sequence, key.data, packet))
        now = time.monotonic()
        while queue and queue[0][0] <= now:
            _, _, fd, packet = heapq.heappop(queue)
            try:
                os.write(fd, packet)
            except OSError:
                pass  # the kernel drops what it cannot take, as a full link does
    return 0


if __name__ == "__main__":
    sys.exit(main())
