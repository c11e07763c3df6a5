"""An independent OSC receiver for the `fuzzyface stream` test: python-osc
parses every UDP datagram on loopback; the frames go to stdout as JSON.

    python osc_receiver.py [IDLE_SECONDS] [MAX_SECONDS]

Prints the port it listens on (one line), then, once no datagram has come
for IDLE_SECONDS after the first (default 1.5) or MAX_SECONDS have passed
(default 60), one JSON list: per datagram, the receive time in seconds and
its messages as [address, [arguments...]]."""

import json
import socket
import sys
import time

from pythonosc.osc_packet import OscPacket

idle = float(sys.argv[1]) if len(sys.argv) > 1 else 1.5
limit = float(sys.argv[2]) if len(sys.argv) > 2 else 60.0
sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
sock.bind(("127.0.0.1", 0))
print(sock.getsockname()[1], flush=True)
sock.settimeout(0.1)
frames, start, last = [], time.monotonic(), None
while time.monotonic() - start < limit:
    try:
        data, _ = sock.recvfrom(65536)
    except socket.timeout:
        if last is not None and time.monotonic() - last > idle:
            break
        continue
    last = time.monotonic()
    packet = OscPacket(data)
    frames.append({
        "t": last,
        "messages": [[m.message.address, list(m.message.params)] for m in packet.messages],
    })
json.dump(frames, sys.stdout)
