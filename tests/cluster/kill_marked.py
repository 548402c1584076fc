#!/usr/bin/env python3
"""kill_marked.py VALUE [SIGNAL] [--list]: every process whose environment holds
CUSPIDAL_CLUSTER_TEST=VALUE (the daemons a cluster test started, their job processes), except
this one and its ancestors, gets SIGNAL (default KILL); prints the pids. With --list only prints
them (pid and command)."""
import os
import signal
import sys

value = sys.argv[1]
sig = getattr(signal, "SIG" + sys.argv[2]) if len(sys.argv) > 2 and sys.argv[2] != "--list" else signal.SIGKILL
only_list = "--list" in sys.argv
mark = b"CUSPIDAL_CLUSTER_TEST=" + value.encode()
skip, p = set(), os.getpid()
while p > 1:  # this process and its ancestors (the test itself)
    skip.add(p)
    try:
        with open(f"/proc/{p}/stat", "rb") as f:
            p = int(f.read().rsplit(b")", 1)[1].split()[1])
    except OSError:
        break
for d in os.listdir("/proc"):
    if not d.isdigit() or int(d) in skip:
        continue
    try:
        with open(f"/proc/{d}/environ", "rb") as f:
            env = f.read().split(b"\0")
        with open(f"/proc/{d}/cmdline", "rb") as f:
            cmd = f.read().replace(b"\0", b" ").decode(errors="replace").strip()
    except OSError:
        continue
    if mark in env:
        if only_list:
            print(d, cmd)
        else:
            try:
                os.kill(int(d), sig)
                print(d, cmd)
            except ProcessLookupError:
                pass
