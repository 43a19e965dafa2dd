#!/usr/bin/env python3
"""Checks an MCAP log of dorsal (`--mcap FILE`) with the tools ROS 2 and Foxglove users use: the Python `mcap`
reader and `mcap-ros2-support`'s CDR decoder decode every message from the file's own `ros2msg` schemas, and the
`/pose` messages equal the CSV's x_m, y_m, z_m columns (the same run's `--csv`) within 1e-6 m, row by row.

Usage: check-mcap.py FILE.mcap [FILE.csv]    (pip install mcap mcap-ros2-support)
Without the CSV (a sweep's file: several runs) every message is decoded and every run named in a `run` metadata
record whose namespace holds its topics.
Prints a summary; exits 1 on a message that does not decode, a missing schema or a pose that differs.
"""

import csv
import math
import sys
from collections import Counter

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

TOLERANCE_M = 1e-6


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
            schema = summary.schemas.get(channel.schema_id)
            if schema is None or schema.encoding != "ros2msg" or channel.message_encoding != "cdr":
                failures.append(f"{channel.topic}: no ros2msg schema or not CDR")
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            counts[channel.topic] += 1
            types[channel.topic] = schema.name
            if channel.topic == "/pose":
                p = decoded.pose.position
                stamp = decoded.header.stamp.sec + decoded.header.stamp.nanosec * 1e-9
                poses.append((message.log_time, stamp, p.x, p.y, p.z))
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
    worst = 0.0
    for k, (pose, row) in enumerate(zip(poses, rows)):
        log_time, stamp, x, y, z = pose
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
        print(f"poses against {csv_path}: {len(poses)} of {len(rows)} rows, largest difference {worst:.2e} m")
    for failure in failures[:20]:
        print(f"FAIL {failure}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2] if len(sys.argv) == 3 else None))
