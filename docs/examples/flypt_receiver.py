#!/usr/bin/env python3
"""Receive `trackride live --format flypt` lines (docs/live.md, "format flypt"), print the pose.
Usage: flypt_receiver.py PORT BITS
Then:  trackride live S.toml --format flypt --udp-out 127.0.0.1:PORT --axis-bits BITS \\
           --axis-format 'A{surge}B{sway}C{heave}D{roll}E{pitch}F{yaw}\\n'
Axis scales L are those of the 6dof2000e preset (the larger excursion of each axis); a motion
controller would hold its own. Each integer n maps back to x = (n / (2^BITS - 1) * 2 - 1) * L."""
import math, re, socket, sys

port, bits = int(sys.argv[1]), int(sys.argv[2])
top = 2 ** bits - 1
L = [0.259, 0.259, 0.178, math.radians(21), math.radians(22), math.radians(22)]
LINE = re.compile(r"A(\d+)B(\d+)C(\d+)D(\d+)E(\d+)F(\d+)\s*$")
sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
sock.bind(("127.0.0.1", port))
sock.settimeout(2.0)  # the last line is the parked pose; silence after it ends the program
try:
    while True:
        text = sock.recv(2048).decode("ascii")
        m = LINE.match(text)
        if not m:
            print(f"line not in the layout: {text!r}"); continue
        x = [(int(n) / top * 2 - 1) * l for n, l in zip(m.groups(), L)]
        print(" ".join(f"{v:+.4f}" for v in x))
except socket.timeout:
    pass
