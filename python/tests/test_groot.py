"""Groot2 live monitoring (`run-tree --groot PORT --realtime`) seen by a client written from
BehaviorTree.CPP's `groot2_protocol.h` alone (pyzmq): ZeroMQ REQ, a 6-byte request header
(protocol 2, the request type, a 32-bit id, native byte order as the header's memcpy), a reply
of that header plus the tree's 16-byte id, then the body. The client fetches the tree, polls the
statuses while an episode runs at wall-clock speed, and must see the leaves run in the order the
run's own tick log records them."""

import random
import socket
import struct
import subprocess
import time
import json
import xml.etree.ElementTree as ET

import msgpack
import pytest
import zmq

IDLE, RUNNING, SUCCESS, FAILURE = 0, 1, 2, 3


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Groot:
    def __init__(self, port):
        self.ctx = zmq.Context()
        self.sock = self.ctx.socket(zmq.REQ)
        self.sock.setsockopt(zmq.RCVTIMEO, 2000)
        self.sock.setsockopt(zmq.LINGER, 0)
        self.sock.connect(f"tcp://127.0.0.1:{port}")

    def request(self, kind, body=None):
        rid = random.getrandbits(32)
        head = struct.pack("<BBI", 2, ord(kind), rid)
        self.sock.send_multipart([head] if body is None else [head, body])
        parts = self.sock.recv_multipart()
        assert len(parts[0]) == 22, parts[0]
        protocol, typ, echoed = struct.unpack("<BBI", parts[0][:6])
        assert (protocol, chr(typ), echoed) == (2, kind, rid)
        return parts[0][6:], parts[1:]

    def close(self):
        self.sock.close()
        self.ctx.term()


def fetch_tree(port, proc):
    """A client connected to the run on `port` and the tree's id and XML, once the server
    answers (it binds before the episode starts)."""
    deadline = time.time() + 30
    while True:
        client = Groot(port)
        try:
            tree_id, (xml_bytes,) = client.request("T")
            return client, tree_id, xml_bytes
        except zmq.Again:
            client.close()
            assert time.time() < deadline and proc.poll() is None, proc.stderr.read().decode()


def statuses(body):
    assert len(body) % 3 == 0
    return {struct.unpack_from("<H", body, i)[0]: body[i + 2] for i in range(0, len(body), 3)}


def test_groot2_client_follows_a_running_tree(run_tree, tmp_path):
    port = free_port()
    ticks = tmp_path / "ticks.jsonl"
    proc = subprocess.Popen(
        [run_tree, "trees/stack.yaml", "--episodes", "1", "--groot", str(port), "--realtime",
         "--tick-log", str(ticks)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    client = None
    try:
        client, tree_id, xml_bytes = fetch_tree(port, proc)
        root = ET.fromstring(xml_bytes.decode())
        paths = {int(e.get("_uid")): e.get("_fullpath") for e in root.iter() if e.get("_uid")}
        assert paths, "the tree XML carries _uid attributes"
        leaves = {uid for uid, p in paths.items()
                  if not any(q.startswith(p + "/") or q.startswith(p + "[") for q in paths.values())}

        # The blackboard, as MessagePack {name: {key: value}}.
        _, (bb,) = client.request("B", b"MainTree")
        assert msgpack.unpackb(bb)["MainTree"]["source"] == "cubeA"
        # What arbor does not serve is a two-part error, not a hang.
        client.sock.send_multipart([struct.pack("<BBI", 2, ord("D"), 7)])
        assert client.sock.recv_multipart()[0] == b"error"

        seen = []          # running leaves, in the order the polls first saw them
        last = None
        polls = 0
        while proc.poll() is None:
            try:
                head, (body,) = client.request("S")
            except zmq.Again:
                break      # the run ended between two polls
            assert head == tree_id, "one tree id for the whole run"
            polls += 1
            st = statuses(body)
            assert set(st) == set(paths), "a status for every node of the tree"
            running = [u for u in sorted(st) if st[u] == RUNNING and u in leaves]
            if running and running[-1] != last:
                last = running[-1]
                seen.append(paths[last])
            time.sleep(0.01)
        out, err = proc.communicate(timeout=60)
        assert proc.returncode == 0, err.decode()
        assert b"Groot2: trees/stack.yaml on port" in err
    finally:
        if client:
            client.close()
        if proc.poll() is None:
            proc.kill()

    # The tick log's leaves, each with how long it ran.
    runs = []
    started = {}
    for line in ticks.read_text().splitlines()[1:]:
        e = json.loads(line)
        if "node" not in e or e["node"] not in {paths[u] for u in leaves}:
            continue
        if e["to"] == "running":
            started[e["node"]] = e["t_s"]
        elif e["from"] == "running":
            t0 = started.pop(e["node"])
            runs.append((t0, e["node"], e["t_s"] - t0))
    runs.sort()
    logged = [n for _, n, _ in runs]
    assert polls > 50, f"{polls} polls: the episode ran at wall-clock speed"
    # What the client saw is what the log records, in its order: every leaf that ran for a
    # tenth of a second or more (two control periods), and nothing the log does not have.
    it = iter(logged)
    assert all(any(s == l for l in it) for s in seen), f"seen {seen}\nlogged {logged}"
    long_runs = [n for _, n, d in runs if d >= 0.1]
    it = iter(seen)
    assert all(any(s == l for s in it) for l in long_runs), f"missed: seen {seen}\nlong {long_runs}"


def test_groot2_shows_a_learned_choice_as_a_custom_control_node(run_tree):
    port = free_port()
    proc = subprocess.Popen(
        [run_tree, "trees/hockey_play_choose.yaml", "--episodes", "1", "--world", "serves=1",
         "--groot", str(port), "--realtime"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    client = None
    try:
        client, _, xml_bytes = fetch_tree(port, proc)
        root = ET.fromstring(xml_bytes.decode())
        choose = [e for e in root.iter("Choose") if e.get("_uid")]
        assert len(choose) == 1, "the node is in the tree under its BT.CPP ID"
        assert choose[0].get("rechoose") == "tick"
        assert [c.tag for c in choose[0]] == ["Defend", "Hit", "Prepare", "Ready"]
        models = [m for m in root.iter("Control") if m.get("ID") == "Choose"]
        assert models and {p.get("name") for p in models[0].iter("input_port")} == {"rechoose", "observation", "model"}
        uid = int(choose[0].get("_uid"))
        seen = set()
        while proc.poll() is None:
            try:
                _, (body,) = client.request("S")
            except zmq.Again:
                break
            seen.add(statuses(body)[uid])
            time.sleep(0.02)
        assert proc.wait(timeout=60) == 0, proc.stderr.read().decode()
        assert RUNNING in seen, "the choice is seen running live"
    finally:
        if client:
            client.close()
        if proc.poll() is None:
            proc.kill()
