#!/usr/bin/env python3
"""Receive `trackride live --format moog` commands (docs/live.md, "format moog"), print them.
Usage: moog_receiver.py [PORT]   (then: trackride live S.toml --format moog --udp-out 127.0.0.1:PORT)
Stands in for a Moog 6DOF2000E-class motion base: decodes each 32-byte big-endian command, checks
that the base is engaged before it is asked to move, and stops at the park command."""
import socket, struct, sys

WORDS = {170: "DOF MODE", 180: "ENGAGE", 130: "NEW POSITION", 210: "PARK"}
LAYOUT = struct.Struct(">I6fI")  # word; roll, pitch, heave, surge, yaw, lateral; unused
sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
sock.bind(("127.0.0.1", int(sys.argv[1]) if len(sys.argv) > 1 else 991))
engaged = False
while True:
    data = sock.recv(2048)
    if len(data) != LAYOUT.size:
        print(f"{len(data)}-byte datagram, not a motion command: dropped"); continue
    word, roll, pitch, heave, surge, yaw, lateral, _ = LAYOUT.unpack(data)
    name = WORDS.get(word, f"unknown word {word}")
    if word == 180:
        engaged = True
    if word == 130 and not engaged:
        print("NEW POSITION before ENGAGE: a real base would ignore it")
    # Back to trackride's axes (x forward, y left, z up) from the base's x forward, y right, z down.
    pose = (surge, -lateral, -heave, roll, -pitch, -yaw)
    print(f"{name:<12} surge {pose[0]:+.4f} sway {pose[1]:+.4f} heave {pose[2]:+.4f} m  "
          f"roll {pose[3]:+.4f} pitch {pose[4]:+.4f} yaw {pose[5]:+.4f} rad")
    if word == 210:
        break
