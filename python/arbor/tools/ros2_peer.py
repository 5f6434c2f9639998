"""An independent ROS 2 peer of arbor's served robot: Eclipse Cyclone DDS (its Python binding,
no ROS install) subscribes to `rt/joint_states` and publishes a `trajectory_msgs/JointTrajectory`
each period that the served robot executes, while `rosbags` (a serializer nobody here wrote)
checks the bytes on the wire against the ROS 2 type definitions. Run by its path; it imports
nothing of arbor. Prints one JSON object: what it saw and what it checked.

    ROS_DOMAIN_ID=7 python python/arbor/tools/ros2_peer.py --seed 3 --periods 50 --joint 0 --move 0.2
"""

import argparse
import json
import os
import sys
import time
from dataclasses import dataclass, field

import numpy as np
from cyclonedds.core import InstanceState, Policy, Qos, SampleState, ViewState
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
import cyclonedds.idl.annotations as annotate
import cyclonedds.idl.types as types
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration
from cyclonedds._clayer import ddspy_take
from rosbags.typesys import Stores, get_typestore


# ROS 2's types as its DDS layer names them (rosidl's `pkg::msg::dds_::Name_`), final, XCDR1.
@dataclass
@annotate.final
class Time_(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: types.int32 = 0
    nanosec: types.uint32 = 0


@dataclass
@annotate.final
class Duration_(IdlStruct, typename="builtin_interfaces::msg::dds_::Duration_"):
    sec: types.int32 = 0
    nanosec: types.uint32 = 0


@dataclass
@annotate.final
class Header_(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time_ = field(default_factory=Time_)
    frame_id: str = ""


@dataclass
@annotate.final
class JointState_(IdlStruct, typename="sensor_msgs::msg::dds_::JointState_"):
    header: Header_ = field(default_factory=Header_)
    name: types.sequence[str] = field(default_factory=list)
    position: types.sequence[types.float64] = field(default_factory=list)
    velocity: types.sequence[types.float64] = field(default_factory=list)
    effort: types.sequence[types.float64] = field(default_factory=list)


@dataclass
@annotate.final
class JointTrajectoryPoint_(IdlStruct, typename="trajectory_msgs::msg::dds_::JointTrajectoryPoint_"):
    positions: types.sequence[types.float64] = field(default_factory=list)
    velocities: types.sequence[types.float64] = field(default_factory=list)
    accelerations: types.sequence[types.float64] = field(default_factory=list)
    effort: types.sequence[types.float64] = field(default_factory=list)
    time_from_start: Duration_ = field(default_factory=Duration_)


@dataclass
@annotate.final
class JointTrajectory_(IdlStruct, typename="trajectory_msgs::msg::dds_::JointTrajectory_"):
    header: Header_ = field(default_factory=Header_)
    joint_names: types.sequence[str] = field(default_factory=list)
    points: types.sequence[JointTrajectoryPoint_] = field(default_factory=list)


@dataclass
@annotate.final
class String_(IdlStruct, typename="std_msgs::msg::dds_::String_"):
    data: str = ""


ANY = SampleState.Any | ViewState.Any | InstanceState.Any


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--periods", type=int, default=50)
    ap.add_argument("--joint", type=int, default=0, help="the joint moved")
    ap.add_argument("--move", type=float, default=0.2, help="how far, rad, over the periods")
    ap.add_argument("--period", type=float, default=0.02, help="the robot's control period, s")
    ap.add_argument("--timeout", type=float, default=20.0)
    args = ap.parse_args()

    store = get_typestore(Stores.ROS2_HUMBLE)
    T = store.types
    qos = Qos(
        Policy.Reliability.Reliable(duration(seconds=1)),
        Policy.History.KeepLast(10),
        Policy.Durability.Volatile,
    )
    dp = DomainParticipant(int(os.environ.get("ROS_DOMAIN_ID", "0")))
    states = DataReader(dp, Topic(dp, "rt/joint_states", JointState_, qos=qos), qos=qos)
    command = DataWriter(dp, Topic(dp, "rt/arbor/joint_trajectory", JointTrajectory_, qos=qos), qos=qos)
    episode = DataWriter(dp, Topic(dp, "rt/arbor/episode", String_, qos=qos), qos=qos)

    def next_state(after_ns: int, deadline: float):
        """The next joint state stamped after `after_ns`, as raw CDR bytes and decoded by both."""
        while time.time() < deadline:
            for raw, info in ddspy_take(states._ref, ANY, 10):
                if not info.valid_data:
                    continue
                raw = bytes(raw)
                cdds = JointState_.deserialize(raw, has_header=True)
                stamp = cdds.header.stamp.sec * 10**9 + cdds.header.stamp.nanosec
                if stamp > after_ns:
                    return raw, cdds, stamp
            time.sleep(0.0005)
        return None

    reset = json.dumps({"reset": {"index": 0, "seed": args.seed, "ticks_reported": False}})
    deadline = time.time() + args.timeout
    first = None
    while first is None and time.time() < deadline:
        episode.write(String_(reset))
        got = next_state(-1, min(deadline, time.time() + 0.2))
        if got is not None and got[2] == 0:
            first = got
    if first is None:
        print(json.dumps({"error": "no joint state answered the reset"}))
        return 1

    checked = 0
    mismatches = []
    raw, state, stamp = first
    q0 = list(state.position)
    names = list(state.name)
    sent_equal = True
    for k in range(args.periods):
        # The bytes on the wire, read by rosbags against ROS 2's own definition of the type.
        ros = store.deserialize_cdr(raw, "sensor_msgs/msg/JointState")
        if list(ros.name) != list(state.name) or not np.array_equal(ros.position, np.array(state.position)):
            mismatches.append(k)
        if bytes(store.serialize_cdr(ros, "sensor_msgs/msg/JointState")) != raw:
            mismatches.append(k)
        checked += 1
        # The command: the chosen joint along a ramp, the others held where they started.
        s = (k + 1) / args.periods
        q = list(q0)
        q[args.joint] = q0[args.joint] + args.move * s
        qd = [0.0] * len(q)
        qd[args.joint] = args.move / (args.periods * args.period)
        if k + 1 == args.periods:
            qd[args.joint] = 0.0
        msg = JointTrajectory_(
            Header_(Time_(state.header.stamp.sec, state.header.stamp.nanosec), ""),
            names,
            [JointTrajectoryPoint_(positions=q, velocities=qd, time_from_start=Duration_(0, int(args.period * 1e9)))],
        )
        e = np.array([], dtype=np.float64)
        ros_msg = T["trajectory_msgs/msg/JointTrajectory"](
            header=T["std_msgs/msg/Header"](
                stamp=T["builtin_interfaces/msg/Time"](sec=state.header.stamp.sec, nanosec=state.header.stamp.nanosec),
                frame_id="",
            ),
            joint_names=names,
            points=[
                T["trajectory_msgs/msg/JointTrajectoryPoint"](
                    positions=np.array(q), velocities=np.array(qd), accelerations=e, effort=e,
                    time_from_start=T["builtin_interfaces/msg/Duration"](sec=0, nanosec=int(args.period * 1e9)),
                )
            ],
        )
        sent_equal &= bytes(store.serialize_cdr(ros_msg, "trajectory_msgs/msg/JointTrajectory")) == msg.serialize()
        command.write(msg)
        got = next_state(stamp, time.time() + args.timeout)
        if got is None:
            print(json.dumps({"error": f"no joint state after period {k}"}))
            return 1
        raw, state, stamp = got
    # Settle: hold the last command a few periods more.
    for _ in range(25):
        msg.header.stamp = Time_(state.header.stamp.sec, state.header.stamp.nanosec)
        command.write(msg)
        got = next_state(stamp, time.time() + args.timeout)
        if got is None:
            break
        raw, state, stamp = got
    episode.write(String_(json.dumps("stop")))
    time.sleep(0.3)
    print(json.dumps({
        "names": names,
        "q0": q0,
        "q_end": list(state.position),
        "t_end": stamp * 1e-9,
        "states_checked": checked,
        "mismatches": mismatches,
        "sent_bytes_match_rosbags": bool(sent_equal),
    }))
    return 0


if __name__ == "__main__":
    sys.exit(main())
