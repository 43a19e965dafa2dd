#!/usr/bin/env python3
"""Checks an MCAP log of dorsal (`--mcap FILE`) with the tools ROS 2 and Foxglove users use: the Python `mcap`
reader and `mcap-ros2-support`'s CDR decoder decode every message from the file's own `ros2msg` schemas, and the
`/pose` messages equal the CSV's x_m, y_m, z_m columns (the same run's `--csv`) within 1e-6 m and its roll, pitch
and heading within 2e-6°, row by row; every topic is a valid ROS 2 name.

Usage: check-mcap.py FILE.mcap [FILE.csv]    (pip install mcap mcap-ros2-support)
Without the CSV (a sweep's file: several runs) every message is decoded and every run named in a `run` metadata
record whose namespace holds its topics.
Prints a summary; exits 1 on a message that does not decode, a missing schema or a pose that differs.
"""

import csv
import math
import re
import sys
from collections import Counter

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

TOLERANCE_M = 1e-6
ANGLE_TOLERANCE_DEG = 2e-6  # the CSV's 6 decimals


# A ROS 2 name's tokens: letters, digits and `_`, not starting with a digit.
ROS_TOKEN = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def euler_deg(q):
    """Roll, pitch and yaw (deg, z-y-x) of a world-from-body quaternion."""
    roll = math.atan2(2 * (q.w * q.x + q.y * q.z), 1 - 2 * (q.x * q.x + q.y * q.y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (q.w * q.y - q.z * q.x))))
    yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
    return tuple(math.degrees(a) for a in (roll, pitch, yaw))


def wrapped_deg(d):
    return (d + 180.0) % 360.0 - 180.0


def main(mcap_path: str, csv_path) -> int:
    rows = []
    if csv_path is not None:
        with open(csv_path, newline="") as f:
            rows = list(csv.DictReader(f))
    failures = []
    counts = Counter()
    types = {}
    poses = []
    with open(mcap_path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        for channel in summary.channels.values():
            if not all(ROS_TOKEN.match(token) for token in channel.topic.split("/")[1:]):
                failures.append(f"{channel.topic}: not a ROS 2 topic name")
            schema = summary.schemas.get(channel.schema_id)
            if schema is None or schema.encoding != "ros2msg" or channel.message_encoding != "cdr":
                failures.append(f"{channel.topic}: no ros2msg schema or not CDR")
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            counts[channel.topic] += 1
            types[channel.topic] = schema.name
            if channel.topic == "/pose":
                p, q = decoded.pose.position, decoded.pose.orientation
                stamp = decoded.header.stamp.sec + decoded.header.stamp.nanosec * 1e-9
                poses.append((message.log_time, stamp, p.x, p.y, p.z, euler_deg(q)))
        records = [(m.name, dict(m.metadata)) for m in reader.iter_metadata()]
        metadata = dict(records)
    if csv_path is None:
        runs = [entries for name, entries in records if name == "run"]
        if not runs:
            failures.append("no `run` metadata record")
        for entries in runs:
            pose = f"{entries.get('namespace', '')}/pose"
            if not entries.get("label") or counts[pose] == 0:
                failures.append(f"run {entries.get('label')!r}: no label or no messages on {pose}")
        print(f"{mcap_path}: {len(runs)} runs named: {[r.get('label') for r in runs]}")
        rows = poses = []
    elif len(poses) != len(rows):
        failures.append(f"/pose: {len(poses)} messages, the CSV {len(rows)} rows")
    worst, worst_angle = 0.0, 0.0
    for k, (pose, row) in enumerate(zip(poses, rows)):
        log_time, stamp, x, y, z, angles = pose
        for value, column in zip(angles, ("roll_deg", "pitch_deg", "heading_deg")):
            error = abs(wrapped_deg(value - float(row[column])))
            worst_angle = max(worst_angle, error)
            if not math.isfinite(value) or error > ANGLE_TOLERANCE_DEG:
                failures.append(f"/pose {k} {column}: {value} vs the CSV's {row[column]}")
        t = float(row["time_s"])
        if abs(log_time * 1e-9 - t) > 1e-4 or abs(stamp - t) > 1e-4:
            failures.append(f"/pose {k}: stamped {stamp} s (log time {log_time} ns), the CSV's time {t} s")
        for value, column in ((x, "x_m"), (y, "y_m"), (z, "z_m")):
            error = abs(value - float(row[column]))
            worst = max(worst, error)
            if not math.isfinite(value) or error > TOLERANCE_M:
                failures.append(f"/pose {k} {column}: {value} vs the CSV's {row[column]}")
    print(f"{mcap_path}: {sum(counts.values())} messages decoded on {len(counts)} topics")
    for topic in sorted(counts):
        print(f"  {topic:40} {types[topic]:34} {counts[topic]}")
    for name, entries in metadata.items():
        print(f"  metadata {name}: {entries}")
    if csv_path is not None:
        print(f"poses against {csv_path}: {len(poses)} of {len(rows)} rows, largest difference {worst:.2e} m, "
              f"{worst_angle:.2e}° in roll, pitch and heading")
    for failure in failures[:20]:
        print(f"FAIL {failure}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2] if len(sys.argv) == 3 else None))
