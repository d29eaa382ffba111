#!/usr/bin/env python3
"""An independent DDS subscriber (Eclipse Cyclone DDS, PyPI `cyclonedds`) for
topics of the usv-nav stack. Prints one JSON line per received sample.

    cyclone_listen.py --topic rt/usv/nav/cg/fix --type sensor_msgs/msg/NavSatFix \\
        --domain 0 --count 5 --timeout 20

Types: sensor_msgs/msg/NavSatFix, usv_msgs/msg/CgState,
diagnostic_msgs/msg/DiagnosticArray (and their nested types), written below as
cyclonedds.idl dataclasses from the ROS 2 Jazzy definitions and from
msgs/msg/*.msg, with the ROS 2 DDS type names (`pkg::msg::dds_::Name_`).
`--check-cdr CASES.json` checks these classes against the Rust bytes of
msgs/tests/cdr_golden.rs (the Rust test runs it), so they cannot drift.

QoS (reader): keep last --depth (10), best effort and volatile by default,
which is what the stack's SENSOR_STREAM topics publish
(usv_msgs::topics::NAV_CG_FIX.qos, NAV_CG.qos). A best-effort volatile reader
matches reliable and transient-local writers too; pass --reliability reliable
(for /diagnostics, Qos::DIAGNOSTICS) or --durability transient_local to ask
for what those topics offer. Data representation XCDR1, as ROS 2 uses.

Network: unless CYCLONEDDS_URI is set already, Cyclone is configured for
loopback only: interface `lo`, no multicast, unicast discovery to 127.0.0.1
(ParticipantIndex auto), so discovery is fast and no packet leaves the
machine. `--multicast` keeps `lo` but allows multicast (e.g. inside a network
namespace whose `lo` has the MULTICAST flag).

Output: stdout, one JSON object per sample with every field of the message
(non-finite floats as the strings "NaN", "Infinity", "-Infinity", so the
line is strict JSON). Progress (matched publishers, timing) goes to stderr.
Exit status: 0 after --count samples; 3 on timeout; 2 on bad arguments.
"""


import argparse
import dataclasses
import json
import math
import os
import sys
import time
from dataclasses import dataclass

from cyclonedds.idl import IdlStruct
from cyclonedds.idl._support import Endianness
from cyclonedds.idl.types import array, float64, int8, int32, sequence, uint8, uint16, uint32, uint64

# --- Types -------------------------------------------------------------------
# Field order and types are those of the .msg files; the CDR layout depends on
# both. ROS `byte` is IDL `octet`, on the wire the same as uint8.


@dataclass
class Time(IdlStruct, typename='builtin_interfaces::msg::dds_::Time_'):
    sec: int32
    nanosec: uint32


@dataclass
class Header(IdlStruct, typename='std_msgs::msg::dds_::Header_'):
    stamp: Time
    frame_id: str


@dataclass
class NavSatStatus(IdlStruct, typename='sensor_msgs::msg::dds_::NavSatStatus_'):
    status: int8
    service: uint16


@dataclass
class NavSatFix(IdlStruct, typename='sensor_msgs::msg::dds_::NavSatFix_'):
    header: Header
    status: NavSatStatus
    latitude: float64
    longitude: float64
    altitude: float64
    position_covariance: array[float64, 9]
    position_covariance_type: uint8


@dataclass
class KeyValue(IdlStruct, typename='diagnostic_msgs::msg::dds_::KeyValue_'):
    key: str
    value: str


@dataclass
class DiagnosticStatus(IdlStruct, typename='diagnostic_msgs::msg::dds_::DiagnosticStatus_'):
    level: uint8  # byte
    name: str
    message: str
    hardware_id: str
    values: sequence[KeyValue]


@dataclass
class DiagnosticArray(IdlStruct, typename='diagnostic_msgs::msg::dds_::DiagnosticArray_'):
    header: Header
    status: sequence[DiagnosticStatus]


# From msgs/msg/HullPoint.msg.
@dataclass
class HullPoint(IdlStruct, typename='usv_msgs::msg::dds_::HullPoint_'):
    name: str
    offset_body_m: array[float64, 3]
    latitude_rad: float64
    longitude_rad: float64
    altitude_m: float64


# From msgs/msg/CgState.msg.
@dataclass
class CgState(IdlStruct, typename='usv_msgs::msg::dds_::CgState_'):
    header: Header
    seq: uint32
    latitude_rad: float64
    longitude_rad: float64
    altitude_m: float64
    position_covariance: array[float64, 9]
    position_covariance_type: uint8
    fix_status: int8
    heading_rad: float64
    heading_age_s: float64
    rate_of_turn_radps: float64
    rate_of_turn_valid: bool
    course_over_ground_rad: float64
    speed_over_ground_mps: float64
    velocity_valid: bool
    drift_angle_rad: float64
    hull_points: sequence[HullPoint]


# Types one can listen to, by ROS name.
TOPIC_TYPES: dict[str, type[IdlStruct]] = {
    'sensor_msgs/msg/NavSatFix': NavSatFix,
    'usv_msgs/msg/CgState': CgState,
    'diagnostic_msgs/msg/DiagnosticArray': DiagnosticArray,
}
# Every type defined here (also checked by --check-cdr).
ALL_TYPES: dict[str, type[IdlStruct]] = {
    **TOPIC_TYPES,
    'builtin_interfaces/msg/Time': Time,
    'std_msgs/msg/Header': Header,
    'sensor_msgs/msg/NavSatStatus': NavSatStatus,
    'diagnostic_msgs/msg/KeyValue': KeyValue,
    'diagnostic_msgs/msg/DiagnosticStatus': DiagnosticStatus,
    'usv_msgs/msg/HullPoint': HullPoint,
}

# Loopback only, unicast discovery (see shared/spec/dds-notes.md): RustDDS
# answers unicast SPDP on 127.0.0.1:7410+2*participant_id.
LOOPBACK_CONFIG = """<CycloneDDS><Domain Id="any">
  <General>
    <Interfaces><NetworkInterface name="lo"/></Interfaces>
    <AllowMulticast>{multicast}</AllowMulticast>
  </General>
  <Discovery>
    <ParticipantIndex>auto</ParticipantIndex>
    <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
    {peers}
  </Discovery>
</Domain></CycloneDDS>"""


def loopback_config(multicast: bool) -> str:
    peers = '' if multicast else '<Peers><Peer address="127.0.0.1"/></Peers>'
    return ' '.join(LOOPBACK_CONFIG.format(multicast='true' if multicast else 'false', peers=peers).split())


# --- JSON ------------------------------------------------------------------------


def plain(value: object) -> object:
    """A sample as JSON-ready data: dataclasses to dicts, non-finite floats to strings."""
    if dataclasses.is_dataclass(value):
        return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return 'NaN' if math.isnan(value) else ('Infinity' if value > 0 else '-Infinity')
    return value


def to_json_line(sample: IdlStruct) -> str:
    return json.dumps(plain(sample), ensure_ascii=False, allow_nan=False, separators=(',', ':'))


# --- --check-cdr -------------------------------------------------------------------


def check_cdr(cases_path: str, report_path: str) -> int:
    """Decode and re-encode the Rust bytes of every case whose type is defined here."""
    data = json.loads(open(cases_path, encoding='utf-8').read())
    report = {name: {'ok': True, 'cases': 0, 'errors': []} for name in ALL_TYPES}
    for case in data['cases']:
        cls = ALL_TYPES.get(case['type'])
        if cls is None:
            continue
        entry = report[case['type']]
        entry['cases'] += 1
        label = case['label']
        raw = bytes.fromhex(case['cdr_hex'])
        want = json.loads(case['value_json'])
        try:
            sample = cls.deserialize(raw)
        except Exception as exc:  # noqa: BLE001
            entry['errors'].append(f'[{label}] Cyclone cannot decode the Rust bytes: {exc!r}')
            continue
        got = plain(sample)
        if json.dumps(got, sort_keys=False) != json.dumps(want, sort_keys=False):
            entry['errors'].append(f'[{label}] decoded {json.dumps(got, ensure_ascii=False)}, '
                                   f'Rust has {json.dumps(want, ensure_ascii=False)}')
        ours = sample.serialize(use_version_2=False, endianness=Endianness.Little)
        if bytes(ours) != raw:
            entry['errors'].append(f'[{label}] Cyclone encodes {len(ours)} bytes {bytes(ours).hex()}, '
                                   f'Rust {len(raw)} bytes {raw.hex()}')
    for name, entry in report.items():
        if entry['cases'] == 0:
            entry['errors'].append('no case of this type in the input')
        entry['ok'] = not entry['errors']
        print(f"{'ok  ' if entry['ok'] else 'FAIL'} cyclonedds {name} ({entry['cases']} cases)")
        for e in entry['errors']:
            print(f'       {e}')
    with open(report_path, 'w', encoding='utf-8') as f:
        json.dump(report, f, indent=2, ensure_ascii=False)
    return 0 if all(e['ok'] for e in report.values()) else 1


# --- Listening ---------------------------------------------------------------------


def log(msg: str) -> None:
    print(f'cyclone_listen: {msg}', file=sys.stderr, flush=True)


def listen(args: argparse.Namespace) -> int:
    if 'CYCLONEDDS_URI' in os.environ:
        log(f'CYCLONEDDS_URI from the environment: {os.environ["CYCLONEDDS_URI"]}')
    else:
        os.environ['CYCLONEDDS_URI'] = loopback_config(args.multicast)

    # Imported only now: the C library reads CYCLONEDDS_URI when the domain is made.
    from cyclonedds.core import Policy, Qos, ReadCondition, SampleState, ViewState, InstanceState, WaitSet
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic
    from cyclonedds.util import duration

    cls = TOPIC_TYPES[args.type]
    t0 = time.monotonic()
    deadline = t0 + args.timeout
    participant = DomainParticipant(args.domain)
    topic = Topic(participant, args.topic, cls)
    reliability = (Policy.Reliability.Reliable(duration(seconds=1)) if args.reliability == 'reliable'
                   else Policy.Reliability.BestEffort)
    durability = (Policy.Durability.TransientLocal if args.durability == 'transient_local'
                  else Policy.Durability.Volatile)
    qos = Qos(reliability, durability, Policy.History.KeepLast(args.depth),
              Policy.DataRepresentation(use_cdrv0_representation=True))
    reader = DataReader(participant, topic, qos=qos)
    log(f'listening on {args.topic} ({cls.__idl_typename__}), domain {args.domain}, '
        f'{args.reliability}/{args.durability}/keep last {args.depth}')

    condition = ReadCondition(reader, SampleState.Any | ViewState.Any | InstanceState.Any)
    waitset = WaitSet(participant)
    waitset.attach(condition)
    log(f'reader ready after {time.monotonic() - t0:.3f} s (at unix time {time.time():.3f})')

    received = 0
    matched_reported = False
    while received < args.count:
        now = time.monotonic()
        if not matched_reported and reader.get_subscription_matched_status().current_count > 0:
            log(f'matched a publisher after {now - t0:.3f} s (at unix time {time.time():.3f})')
            matched_reported = True
        if now >= deadline:
            incompatible = reader.get_requested_incompatible_qos_status()
            log(f'timeout after {args.timeout:g} s: {received} of {args.count} samples'
                + ('' if matched_reported else ', no publisher matched')
                + (f'; {incompatible.total_count} publisher(s) with incompatible QoS '
                   f'(policy id {incompatible.last_policy_id})' if incompatible.total_count else ''))
            return 3
        waitset.wait(duration(seconds=min(0.1, deadline - now)))
        for sample in reader.take(N=args.count - received):
            info = getattr(sample, 'sample_info', None)
            if info is not None and not info.valid_data:
                continue
            print(to_json_line(sample), flush=True)
            received += 1
    log(f'{received} samples in {time.monotonic() - t0:.3f} s')
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--topic', help='DDS topic name, e.g. rt/usv/nav/cg/fix')
    ap.add_argument('--type', choices=sorted(TOPIC_TYPES), help='ROS type of the topic')
    ap.add_argument('--domain', type=int, default=int(os.environ.get('ROS_DOMAIN_ID', '0')),
                    help='DDS domain id (default: ROS_DOMAIN_ID or 0)')
    ap.add_argument('--count', type=int, default=1, help='exit 0 after this many samples (default 1)')
    ap.add_argument('--timeout', type=float, default=30.0, help='exit 3 after this many seconds (default 30)')
    ap.add_argument('--reliability', choices=['best_effort', 'reliable'], default='best_effort')
    ap.add_argument('--durability', choices=['volatile', 'transient_local'], default='volatile')
    ap.add_argument('--depth', type=int, default=10, help='keep-last depth (default 10)')
    ap.add_argument('--multicast', action='store_true', help='allow multicast on lo (default: unicast to 127.0.0.1)')
    ap.add_argument('--check-cdr', metavar='CASES.json', help='check the types against Rust CDR cases and exit')
    ap.add_argument('--report', metavar='REPORT.json', help='with --check-cdr: where to write the verdicts')
    args = ap.parse_args()
    if args.check_cdr:
        if not args.report:
            ap.error('--check-cdr needs --report')
        return check_cdr(args.check_cdr, args.report)
    if not args.topic or not args.type:
        ap.error('--topic and --type are required')
    if args.count < 1 or args.depth < 1 or args.timeout <= 0:
        ap.error('--count and --depth must be >= 1, --timeout > 0')
    return listen(args)


if __name__ == '__main__':
    sys.exit(main())
