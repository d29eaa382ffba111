#!/usr/bin/env python3
"""Rewrites one MCAP file of a rosbag2 bag with zstd-compressed chunks.

    zstd_chunks.py IN.mcap OUT.mcap

Everything else is kept as vessel-bag record wrote it: the profile, every
schema and channel (with its offered_qos_profiles metadata), every message
with its log time, publish time, sequence and CDR bytes, in the same order,
and the `rosbag2` metadata record. Only the chunks are compressed (zstd, as
rosbag2's MCAP storage plugin writes by default; vessel-bag reads them with
ruzstd), so that the committed bags stay small. metadata.yaml is unchanged:
MCAP chunk compression is storage-level, and rosbag2 keeps
compression_format '' for it. Needs the Python packages mcap and zstandard
(the test venv, launch-scripts/setup-python.sh).
"""
import sys

from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer


def main(src: str, dst: str) -> None:
    with open(src, "rb") as f_in, open(dst, "wb") as f_out:
        reader = make_reader(f_in)
        header = reader.get_header()
        writer = Writer(f_out, chunk_size=1024 * 1024, compression=CompressionType.ZSTD)
        writer.start(profile=header.profile, library=header.library)
        schemas: dict[int, int] = {}
        channels: dict[int, int] = {}
        summary = reader.get_summary()
        # Every channel, also those that got no message (rosbag2 lists them).
        for sid, s in sorted(summary.schemas.items()):
            schemas[sid] = writer.register_schema(s.name, s.encoding, s.data)
        for cid, c in sorted(summary.channels.items()):
            channels[cid] = writer.register_channel(c.topic, c.message_encoding, schemas[c.schema_id], c.metadata)
        count = 0
        for _schema, channel, m in reader.iter_messages(log_time_order=False):
            writer.add_message(channels[channel.id], m.log_time, m.data, m.publish_time, m.sequence)
            count += 1
        for md in reader.iter_metadata():
            writer.add_metadata(md.name, md.metadata)
        writer.finish()
    print(f"{dst}: {count} messages, zstd chunks")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
