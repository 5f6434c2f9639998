"""The Foxglove live stream (`run-tree --live PORT`) read by an independent client: a WebSocket
client written here on a plain socket (RFC 6455), speaking the Foxglove WebSocket protocol
(the `foxglove.websocket.v1` protocol, under the subprotocol name `foxglove.sdk.v1` that the
Foxglove app asks for: JSON `serverInfo` and `advertise`, a `subscribe` op, binary message
frames of opcode 1, subscription id u32 LE, log time u64 LE, payload), and decoding the protobuf
messages from the schemas the server advertises (google.protobuf)."""

import base64
import json
import os
import socket
import struct
import subprocess
import time

from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

TOPICS = {"/tf", "/scene", "/joint_states", "/tool/target", "/tool/actual", "/tree"}


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class WebSocket:
    def __init__(self, port, protocol):
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=5)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall((f"GET / HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
                           f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\n"
                           f"Sec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: {protocol}\r\n\r\n").encode())
        head = b""
        while b"\r\n\r\n" not in head:
            chunk = self.sock.recv(1)
            assert chunk, "the server closed during the handshake"
            head += chunk
        status = head.split(b"\r\n")[0]
        assert b" 101 " in status, head
        assert protocol.encode() in head, "the server chose the Foxglove subprotocol"

    def _exact(self, n):
        out = b""
        while len(out) < n:
            chunk = self.sock.recv(n - len(out))
            if not chunk:
                raise EOFError
            out += chunk
        return out

    def recv(self):
        """(opcode, payload) of the next whole message."""
        data, first_op = b"", None
        while True:
            b0, b1 = self._exact(2)
            op, fin, n = b0 & 0x0F, b0 & 0x80, b1 & 0x7F
            if n == 126:
                n = struct.unpack(">H", self._exact(2))[0]
            elif n == 127:
                n = struct.unpack(">Q", self._exact(8))[0]
            mask = self._exact(4) if b1 & 0x80 else None
            payload = self._exact(n)
            if mask:
                payload = bytes(c ^ mask[i % 4] for i, c in enumerate(payload))
            if op >= 8:          # control frames: close, ping, pong
                if op == 8:
                    raise EOFError
                continue
            first_op = op if first_op is None else first_op
            data += payload
            if fin:
                return first_op, data

    def send_text(self, text):
        payload = text.encode()
        mask = os.urandom(4)
        head = bytes([0x81])
        n = len(payload)
        head += bytes([0x80 | n]) if n < 126 else bytes([0x80 | 126]) + struct.pack(">H", n)
        self.sock.sendall(head + mask + bytes(c ^ mask[i % 4] for i, c in enumerate(payload)))


def message_class(channel):
    assert channel["schemaEncoding"] == "protobuf", channel
    fds = descriptor_pb2.FileDescriptorSet.FromString(base64.b64decode(channel["schema"]))
    pool = descriptor_pool.DescriptorPool()
    for f in fds.file:
        pool.Add(f)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(channel["schemaName"]))


def test_foxglove_live_stream_serves_the_episode_as_it_runs(run_tree, tmp_path):
    port = free_port()
    ticks = tmp_path / "ticks.jsonl"
    proc = subprocess.Popen([run_tree, "trees/stack.yaml", "--episodes", "1", "--live", str(port),
                             "--tick-log", str(ticks)], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        deadline = time.time() + 30
        while True:
            try:
                ws = WebSocket(port, "foxglove.sdk.v1")
                break
            except (ConnectionRefusedError, AssertionError, OSError):
                assert time.time() < deadline and proc.poll() is None, proc.stderr.read().decode()
                time.sleep(0.05)
        channels = {}
        while not TOPICS <= set(channels):
            op, data = ws.recv()
            if op == 1:
                msg = json.loads(data)
                if msg["op"] == "advertise":
                    channels.update({c["topic"]: c for c in msg["channels"]})
        subs = {i: channels[t] for i, t in enumerate(sorted(TOPICS))}
        ws.send_text(json.dumps({"op": "subscribe", "subscriptions": [
            {"id": i, "channelId": c["id"]} for i, c in subs.items()]}))
        decoders = {i: (None if c["encoding"] == "json" else message_class(c)) for i, c in subs.items()}

        got = {t: [] for t in TOPICS}
        try:
            while True:
                op, data = ws.recv()
                if op != 2:
                    continue
                assert data[0] == 1, "a message data frame"
                sub, log_ns = struct.unpack_from("<IQ", data, 1)
                payload = data[13:]
                c = subs[sub]
                dec = decoders[sub]
                got[c["topic"]].append((log_ns, json.loads(payload) if dec is None else dec.FromString(payload)))
        except (EOFError, socket.timeout, ConnectionResetError):
            pass       # the run ended and the server with it
        out, err = proc.communicate(timeout=60)
        assert proc.returncode == 0, err.decode()
    finally:
        if proc.poll() is None:
            proc.kill()

    # The robot moved: cubeA, lifted by the pick, ends on cubeB, 4.5 cm higher than it began.
    def cube_a_z(msg):
        return next(t.translation.z for t in msg.transforms if t.child_frame_id == "cubeA")
    tf = got["/tf"]
    assert len(tf) > 50, f"{len(tf)} /tf messages"
    assert cube_a_z(tf[-1][1]) - cube_a_z(tf[0][1]) > 0.04
    # Log times are wall-clock and advance with the episode, in real time (about 5 s of it).
    span_s = (tf[-1][0] - tf[0][0]) * 1e-9
    assert abs(tf[-1][0] * 1e-9 - time.time()) < 60, "stamped with the wall clock"
    assert span_s > 4.0, f"the episode's ~5 s were streamed over {span_s:.2f} s"
    assert got["/scene"] and any(e.id == "cubeA" for e in got["/scene"][0][1].entities)
    assert len(got["/joint_states"][-1][1]["position"]) >= 7

    # The tree's changes arrive as they happen, in the tick log's order.
    logged = []
    for line in ticks.read_text().splitlines()[1:]:
        e = json.loads(line)
        if "node" in e:
            logged.append(f"{e['node']}: {e['from']} -> {e['to']}")
    streamed = [m.message for _, m in got["/tree"]]
    assert streamed, "status changes on /tree"
    # The client subscribed after the first tick or two: what it got is the log's tail, in order.
    assert streamed == logged[len(logged) - len(streamed):], (streamed[:5], logged[:5])
    assert len(streamed) > len(logged) // 2
