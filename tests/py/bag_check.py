#!/usr/bin/env python3
"""Independent readers and a writer for the bags of vessel-bag (tests/bag_record_play.rs).

Run with the interpreter of the venv made by launch-scripts/setup-python.sh.

    bag_check.py read  --bag DIR --msg-dir msgs/msg --report REPORT.json
    bag_check.py write --bag DIR --msg-dir msgs/msg --report REPORT.json

read: opens the bag directory with three readers that share no code with
vessel-bag and reports what each decoded:
  - rosbags.rosbag2.Reader (the plain rosbag2 reader: it silently yields
    nothing from a channel whose QoS or type disagrees with metadata.yaml, so
    its count is compared with metadata.yaml's),
  - rosbags.highlevel.AnyReader, deserializing with the types of the bag's
    own schemas (message definitions stored in the MCAP file),
  - mcap.reader + mcap_ros2.decoder (Foxglove's reader, decoding with the
    schema text of the file).
The types come from the bag's schemas for AnyReader and mcap_ros2; the plain
Reader's raw bytes are deserialized with rosbags' Jazzy store plus
msgs/msg/*.msg, so a definition in the bag that differed from the .msg files
would show up as different values.

REPORT.json:
  {"metadata_count": n,
   "reader_count": n,                    # rosbags.rosbag2.Reader
   "readers": {"anyreader": {topic: [msg, ...]},
               "rosbags_msgfiles": {topic: [msg, ...]},
               "mcap_ros2": {topic: [msg, ...]}},
   "times": {topic: [[log_time, publish_time], ...]},   # from mcap
   "headers": [hex of the first 4 bytes, ...],          # every message
   "raw_equal": bool,       # rosbags and mcap read the same bytes
   "errors": [...], "fatal": null | traceback}
Each msg is the decoded message as JSON (field names as in the .msg).

write [--compress]: writes a small bag with the rosbags Writer (rosbag2 version 9, MCAP,
no QoS recorded, as rosbags does by default): /usv/nav/cg (CgState, 5
messages, seq 0..4, 100 ms apart), /usv/alarms/state (AlertList, 1),
/diagnostics (DiagnosticArray, 1); with --compress in zstd-compressed MCAP
chunks (rosbags' storage compression, the default of rosbag2's MCAP plugin).
REPORT.json lists what was written.
"""

from __future__ import annotations

import argparse
import json
import sys
import traceback
from pathlib import Path

import numpy as np
from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import CompressionFormat, CompressionMode, Reader, StoragePlugin, Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore


def store_with_usv(msg_dir: Path):
    store = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for path in sorted(msg_dir.glob('*.msg')):
        types.update(get_types_from_msg(path.read_text(encoding='utf-8'), f'usv_msgs/msg/{path.stem}'))
    store.register(types)
    return store


NUMPY_DTYPES = {
    'bool': np.bool_, 'byte': np.uint8, 'char': np.uint8, 'uint8': np.uint8, 'int8': np.int8,
    'uint16': np.uint16, 'int16': np.int16, 'uint32': np.uint32, 'int32': np.int32,
    'uint64': np.uint64, 'int64': np.int64, 'float32': np.float32, 'float64': np.float64,
}


def make(store, typename: str, **given):
    """A message of `typename` with the given fields and zero / empty for the
    others, so that a field added to a .msg file later does not break the writer."""
    from rosbags.typesys.base import Nodetype

    def default(nodetype, desc):
        if nodetype == Nodetype.NAME:
            return make(store, desc)
        if nodetype == Nodetype.BASE:
            name = desc[0]
            return '' if name == 'string' else False if name == 'bool' else 0.0 if name.startswith('float') else 0
        (subtype, subdesc), size = desc
        if subtype == Nodetype.BASE and subdesc[0] in NUMPY_DTYPES:
            n = size if nodetype == Nodetype.ARRAY else 0
            return np.zeros(n, dtype=NUMPY_DTYPES[subdesc[0]])
        return [default(subtype, subdesc) for _ in range(size)] if nodetype == Nodetype.ARRAY else []

    fields = store.fielddefs[typename][1]
    unknown = set(given) - {n for n, _ in fields}
    if unknown:
        raise KeyError(f'{typename} has no fields {sorted(unknown)}')
    return store.types[typename](**{n: given[n] if n in given else default(*t) for n, t in fields})


def plain(value):
    """A decoded message (rosbags dataclass or mcap_ros2 object) as JSON values."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (bytes, bytearray)):
        return list(value)
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, (bool, int, float, str)) or value is None:
        return value
    if isinstance(value, np.generic):
        return value.item()
    fields = getattr(value, '__dataclass_fields__', None)
    if fields is not None:
        names = [n for n in fields if n != '__msgtype__']
    else:
        names = [n for n in getattr(value, '__slots__', ()) if not n.startswith('_')]
    # ROS field names are lower case; upper-case names are the .msg constants.
    return {n: plain(getattr(value, n)) for n in names if not n.isupper()}


def read(bag: Path, msg_dir: Path) -> dict:
    report: dict = {'readers': {}, 'times': {}, 'headers': [], 'errors': []}
    store = store_with_usv(msg_dir)

    raw_rosbags = []
    with Reader(bag) as reader:
        report['metadata_count'] = reader.message_count
        out: dict = {}
        n = 0
        for conn, _t, raw in reader.messages():
            n += 1
            raw_rosbags.append(bytes(raw))
            report['headers'].append(bytes(raw[:4]).hex())
            out.setdefault(conn.topic, []).append(plain(store.deserialize_cdr(raw, conn.msgtype)))
        report['reader_count'] = n
        report['readers']['rosbags_msgfiles'] = out

    with AnyReader([bag]) as reader:
        out = {}
        for conn, _t, raw in reader.messages():
            out.setdefault(conn.topic, []).append(plain(reader.deserialize(raw, conn.msgtype)))
        report['readers']['anyreader'] = out

    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    raw_mcap = []
    out = {}
    for path in sorted(bag.glob('*.mcap')):
        with path.open('rb') as f:
            reader = make_reader(f, decoder_factories=[DecoderFactory()])
            header = reader.get_header()
            if header.profile != 'ros2':
                report['errors'].append(f'{path.name}: MCAP profile {header.profile!r}, not ros2')
            for schema, channel, message, decoded in reader.iter_decoded_messages(log_time_order=False):
                if schema.encoding != 'ros2msg':
                    report['errors'].append(f'{channel.topic}: schema encoding {schema.encoding!r}')
                if channel.message_encoding != 'cdr':
                    report['errors'].append(f'{channel.topic}: message encoding {channel.message_encoding!r}')
                if 'offered_qos_profiles' not in channel.metadata:
                    report['errors'].append(f'{channel.topic}: no offered_qos_profiles in the channel metadata')
                raw_mcap.append(bytes(message.data))
                out.setdefault(channel.topic, []).append(plain(decoded))
                report['times'].setdefault(channel.topic, []).append([message.log_time, message.publish_time])
    report['readers']['mcap_ros2'] = out
    # rosbags yields in time order, mcap (log_time_order=False) in file order:
    # compare as multisets.
    report['raw_equal'] = sorted(raw_rosbags) == sorted(raw_mcap)
    return report


def write(bag: Path, msg_dir: Path, compress: bool = False) -> dict:
    store = store_with_usv(msg_dir)
    t0 = 1_767_225_600_000_000_000
    written: dict = {}

    def header(sec: int) -> object:
        return make(store, 'std_msgs/msg/Header', stamp=make(store, 'builtin_interfaces/msg/Time', sec=sec, nanosec=500),
                    frame_id='cg')

    writer = Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP)
    if compress:
        # zstd-compressed MCAP chunks, as `ros2 bag record -s mcap` writes by default.
        writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
    with writer:
        cg = writer.add_connection('/usv/nav/cg', 'usv_msgs/msg/CgState', typestore=store)
        alarms = writer.add_connection('/usv/alarms/state', 'usv_msgs/msg/AlertList', typestore=store)
        diag = writer.add_connection('/diagnostics', 'diagnostic_msgs/msg/DiagnosticArray', typestore=store)
        for i in range(5):
            msg = make(
                store, 'usv_msgs/msg/CgState',
                header=header(1_767_225_600 + i), seq=i,
                latitude_rad=0.81 + i * 1e-6, longitude_rad=0.54, altitude_m=12.5,
                position_covariance=np.array([float(k) for k in range(9)], dtype=np.float64),
                position_covariance_type=2, heading_rad=1.5 + i * 0.01, heading_age_s=0.05,
                rate_of_turn_radps=0.001, rate_of_turn_valid=True, course_over_ground_rad=1.52,
                speed_over_ground_mps=7.7, velocity_valid=True, drift_angle_rad=0.02)
            writer.write(cg, t0 + i * 100_000_000, store.serialize_cdr(msg, 'usv_msgs/msg/CgState'))
            written.setdefault('/usv/nav/cg', []).append({'seq': i, 'heading_rad': 1.5 + i * 0.01})
        alert = make(
            store, 'usv_msgs/msg/Alert',
            id='xte', kind=1, priority=2, base_priority=1, escalated=True, text='XTE 41 m', value=41.5, limit=30.0)
        msg = make(store, 'usv_msgs/msg/AlertList', header=header(1_767_225_600), plan_id='from-rosbags',
                   plan_revision=7, alerts=[alert])
        writer.write(alarms, t0 + 150_000_000, store.serialize_cdr(msg, 'usv_msgs/msg/AlertList'))
        written['/usv/alarms/state'] = [{'plan_id': 'from-rosbags', 'plan_revision': 7}]
        status = make(store, 'diagnostic_msgs/msg/DiagnosticStatus', level=1, name='rosbags_writer', message='warn',
                      hardware_id='py', values=[make(store, 'diagnostic_msgs/msg/KeyValue', key='k', value='v')])
        msg = make(store, 'diagnostic_msgs/msg/DiagnosticArray', header=header(1_767_225_600), status=[status])
        writer.write(diag, t0 + 250_000_000, store.serialize_cdr(msg, 'diagnostic_msgs/msg/DiagnosticArray'))
        written['/diagnostics'] = [{'name': 'rosbags_writer'}]
    return {'written': written}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('mode', choices=['read', 'write'])
    ap.add_argument('--bag', required=True, type=Path)
    ap.add_argument('--msg-dir', required=True, type=Path)
    ap.add_argument('--report', required=True, type=Path)
    ap.add_argument('--compress', action='store_true', help='write: zstd-compressed chunks')
    args = ap.parse_args()
    try:
        report = read(args.bag, args.msg_dir) if args.mode == 'read' else write(args.bag, args.msg_dir, args.compress)
        report['fatal'] = None
    except Exception:  # noqa: BLE001 - the report must say why
        report = {'fatal': traceback.format_exc()}
    args.report.write_text(json.dumps(report, indent=1, ensure_ascii=False), encoding='utf-8')
    if report['fatal']:
        print(report['fatal'], file=sys.stderr)
        return 2
    return 1 if report.get('errors') else 0


if __name__ == '__main__':
    sys.exit(main())
