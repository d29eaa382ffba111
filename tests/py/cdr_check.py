#!/usr/bin/env python3
"""Independent check of the CDR bytes of the Rust message structs (usv-msgs).

Run by msgs/tests/cdr_golden.rs with the interpreter of the venv made by
launch-scripts/setup-python.sh. Usage:

    cdr_check.py --input CASES.json --report REPORT.json --msg-dir msgs/msg --std-dir msgs/std

CASES.json (written by the Rust test):
    {"types": ["pkg/msg/Name", ...],            # every type the Rust test covers
     "cases": [{"type": "pkg/msg/Name", "label": "...",
                "value_json": "{...}",          # serde_json::to_string of the Rust struct
                                                # (a string, so the field order survives)
                "cdr_hex": "00010000...",       # bytes exactly as ros2-client puts them on the wire
                "full_definition": "..."}]}     # TypeInfo::full_definition() (ros2msg bag schema)

The types are NOT taken from the Rust side: the standard ones come from
rosbags' own ROS2_JAZZY typestore, the usv_msgs ones from msgs/msg/*.msg parsed
by rosbags. For each case the checker
  1. checks the JSON field names and order against the .msg definition,
  2. deserializes the Rust bytes with rosbags and compares every field value,
  3. serializes its own message, built from the JSON values, and compares the
     bytes with the Rust bytes exactly,
  4. parses the Rust full_definition with rosbags and compares every type in it
     with the reference definition.
It also compares every copy in msgs/std/<pkg>/msg/*.msg with rosbags' Jazzy
definition field by field (names, types, array sizes, bounds) and constant by
constant.

REPORT.json: {"types": {"pkg/msg/Name": {"ok": bool, "cases": n, "errors": [...]}},
              "std_copies": {"pkg/msg/Name": {"file": "...", "differences": [...]}},
              "fatal": null | "message"}
Exit code: 0 when every type is ok and no std copy differs, 1 otherwise
(the Rust test reads the report for the details, and knows the accepted
std differences).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import traceback
from pathlib import Path

import numpy as np
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.base import Nodetype

USV_PACKAGE = 'usv_msgs'

NUMPY_DTYPES = {
    'bool': np.bool_,
    'byte': np.uint8,
    'char': np.uint8,
    'uint8': np.uint8,
    'int8': np.int8,
    'uint16': np.uint16,
    'int16': np.int16,
    'uint32': np.uint32,
    'int32': np.int32,
    'uint64': np.uint64,
    'int64': np.int64,
    'float32': np.float32,
    'float64': np.float64,
}
INT_RANGES = {
    'byte': (0, 2**8 - 1),
    'char': (0, 2**8 - 1),
    'uint8': (0, 2**8 - 1),
    'int8': (-(2**7), 2**7 - 1),
    'uint16': (0, 2**16 - 1),
    'int16': (-(2**15), 2**15 - 1),
    'uint32': (0, 2**32 - 1),
    'int32': (-(2**31), 2**31 - 1),
    'uint64': (0, 2**64 - 1),
    'int64': (-(2**63), 2**63 - 1),
}


def describe_type(nodetype: Nodetype, desc: object) -> str:
    """A field type in .msg notation, with bounds, for messages."""
    if nodetype == Nodetype.BASE:
        name, bound = desc
        return f'{name}<={bound}' if bound else name
    if nodetype == Nodetype.NAME:
        return str(desc)
    sub, size = desc
    inner = describe_type(*sub)
    if nodetype == Nodetype.ARRAY:
        return f'{inner}[{size}]'
    return f'{inner}[<={size}]' if size else f'{inner}[]'


def compare_definitions(ours: tuple, ref: tuple) -> list[str]:
    """Field-by-field and constant-by-constant differences of two rosbags fielddefs."""
    diffs = []
    our_consts, our_fields = ours
    ref_consts, ref_fields = ref
    our_f = [(n, describe_type(*t)) for n, t in our_fields]
    ref_f = [(n, describe_type(*t)) for n, t in ref_fields]
    if [n for n, _ in our_f] != [n for n, _ in ref_f]:
        diffs.append(f'field names/order: ours {[n for n, _ in our_f]} vs reference {[n for n, _ in ref_f]}')
    ref_types = dict(ref_f)
    for name, typ in our_f:
        if name in ref_types and ref_types[name] != typ:
            diffs.append(f'field {name}: type ours {typ} vs reference {ref_types[name]}')
    our_c = {n: (t, v) for n, t, v in our_consts}
    ref_c = {n: (t, v) for n, t, v in ref_consts}
    for name in ref_c:
        if name not in our_c:
            t, v = ref_c[name]
            diffs.append(f'constant {name}: missing (reference: {t} {name}={v!r})')
    for name in our_c:
        if name not in ref_c:
            t, v = our_c[name]
            diffs.append(f'constant {name}: not in reference (ours: {t} {name}={v!r})')
        elif our_c[name] != ref_c[name]:
            diffs.append(f'constant {name}: ours {our_c[name]} vs reference {ref_c[name]}')
    if [n for n, _, _ in our_consts if n in ref_c] != [n for n, _, _ in ref_consts if n in our_c]:
        diffs.append('constant order differs')
    return diffs


class Checker:
    def __init__(self, msg_dir: Path, std_dir: Path) -> None:
        self.store = get_typestore(Stores.ROS2_JAZZY)
        # The reference definitions: Jazzy's own for the standard types, our
        # .msg files (parsed by rosbags) for usv_msgs. Nothing from Rust.
        self.usv_defs: dict[str, tuple] = {}
        for path in sorted(msg_dir.glob('*.msg')):
            name = f'{USV_PACKAGE}/msg/{path.stem}'
            parsed = get_types_from_msg(path.read_text(encoding='utf-8'), name)
            if set(parsed) != {name}:
                raise RuntimeError(f'{path}: parsed as {sorted(parsed)}')
            self.usv_defs.update(parsed)
        clash = [n for n in self.usv_defs if n in self.store.fielddefs]
        if clash:
            raise RuntimeError(f'usv_msgs types already in the Jazzy store: {clash}')
        self.store.register(self.usv_defs)
        self.std_dir = std_dir
        self.std_copy_differences: dict[str, list[str]] = {}

    def reference(self, typename: str) -> tuple:
        return self.store.fielddefs[typename]

    # --- std copies ---------------------------------------------------------

    def check_std_copies(self) -> dict[str, dict]:
        out = {}
        for path in sorted(self.std_dir.glob('*/msg/*.msg')):
            pkg = path.parent.parent.name
            name = f'{pkg}/msg/{path.stem}'
            rel = str(path.relative_to(self.std_dir.parent))
            if name not in self.store.fielddefs:
                out[name] = {'file': rel, 'differences': [f'{name} is not a ROS 2 Jazzy type']}
                continue
            ours = get_types_from_msg(path.read_text(encoding='utf-8'), name)[name]
            out[name] = {'file': rel, 'differences': compare_definitions(ours, self.reference(name))}
            self.std_copy_differences[name] = out[name]['differences']
        return out

    # --- values ---------------------------------------------------------------

    def compare_value(self, path: str, nodetype: Nodetype, desc: object, got: object, want: object,
                      errors: list[str]) -> None:
        """Compare a value deserialized by rosbags (got) with the Rust JSON value (want)."""
        if nodetype == Nodetype.NAME:
            self.compare_message(path, desc, got, want, errors)
        elif nodetype == Nodetype.BASE:
            self.compare_base(path, desc[0], got, want, errors)
        else:
            sub, size = desc
            if not isinstance(want, list):
                errors.append(f'{path}: JSON value is not a list: {want!r}')
                return
            items = got.tolist() if isinstance(got, np.ndarray) else list(got)
            if nodetype == Nodetype.ARRAY and len(want) != size:
                errors.append(f'{path}: Rust array has {len(want)} elements, .msg says {size}')
            if len(items) != len(want):
                errors.append(f'{path}: {len(items)} elements decoded, Rust has {len(want)}')
                return
            for i, (g, w) in enumerate(zip(items, want)):
                self.compare_value(f'{path}[{i}]', *sub, g, w, errors)

    def compare_base(self, path: str, typ: str, got: object, want: object, errors: list[str]) -> None:
        if typ == 'string':
            ok = isinstance(got, str) and got == want
        elif typ == 'bool':
            ok = isinstance(want, bool) and bool(got) is want
        elif typ in ('float32', 'float64'):
            ok = (isinstance(want, (int, float)) and not isinstance(want, bool)
                  and float(got) == float(want)
                  and math.copysign(1.0, float(got)) == math.copysign(1.0, float(want)))
        else:
            lo, hi = INT_RANGES[typ]
            ok = isinstance(want, int) and not isinstance(want, bool) and lo <= want <= hi and int(got) == want
        if not ok:
            errors.append(f'{path} ({typ}): decoded {got!r}, Rust has {want!r}')

    def compare_message(self, path: str, typename: str, got: object, want: object, errors: list[str]) -> None:
        if not isinstance(want, dict):
            errors.append(f'{path}: JSON value of {typename} is not an object: {want!r}')
            return
        _, fields = self.reference(typename)
        names = [n for n, _ in fields]
        if list(want) != names:
            errors.append(f'{path}: Rust struct fields {list(want)} differ from {typename} fields {names}')
            return
        for name, (nodetype, desc) in fields:
            self.compare_value(f'{path}.{name}', nodetype, desc, getattr(got, name), want[name], errors)

    def build(self, nodetype: Nodetype, desc: object, value: object) -> object:
        """A rosbags value from the Rust JSON value (for rosbags' own serializer)."""
        if nodetype == Nodetype.NAME:
            _, fields = self.reference(desc)
            cls = self.store.types[desc]
            return cls(**{n: self.build(*t, value[n]) for n, t in fields})
        if nodetype == Nodetype.BASE:
            typ = desc[0]
            if typ == 'string':
                return value
            if typ == 'bool':
                return bool(value)
            if typ in ('float32', 'float64'):
                return float(value)
            return int(value)
        sub, _size = desc
        subtype, subdesc = sub
        if subtype == Nodetype.BASE and subdesc[0] in NUMPY_DTYPES:
            return np.array(value, dtype=NUMPY_DTYPES[subdesc[0]])
        return [self.build(subtype, subdesc, v) for v in value]

    def check_full_definition(self, typename: str, text: str, errors: list[str]) -> None:
        try:
            parsed = get_types_from_msg(text, typename)
        except Exception as exc:  # noqa: BLE001 - report any parser failure
            errors.append(f'full_definition does not parse: {exc}')
            return
        need = set()

        def walk(name: str) -> None:
            if name in need:
                return
            need.add(name)
            for _, (nt, desc) in self.reference(name)[1]:
                while nt in (Nodetype.ARRAY, Nodetype.SEQUENCE):
                    nt, desc = desc[0]
                if nt == Nodetype.NAME:
                    walk(desc)

        walk(typename)
        if set(parsed) != need:
            errors.append(f'full_definition defines {sorted(parsed)}, the type needs {sorted(need)}')
        for name in sorted(set(parsed) & need):
            # A difference of a standard type that its msgs/std copy has too
            # is reported once, under std_copies (the text here is that copy).
            known = self.std_copy_differences.get(name, [])
            for d in compare_definitions(parsed[name], self.reference(name)):
                if d not in known:
                    errors.append(f'full_definition, {name}: {d}')

    def check_case(self, case: dict) -> list[str]:
        typename = case['type']
        errors: list[str] = []
        if typename not in self.store.fielddefs:
            return [f'{typename} is neither a Jazzy type nor defined in msgs/msg']
        raw = bytes.fromhex(case['cdr_hex'])
        if raw[:4] != b'\x00\x01\x00\x00':
            errors.append(f'encapsulation header {raw[:4].hex()} is not 00010000 (CDR_LE)')
        # The value as serde_json wrote the struct: parsed here, so that the
        # keys keep the struct's field order (checked against the .msg order).
        value = json.loads(case['value_json'])
        try:
            decoded = self.store.deserialize_cdr(raw, typename)
        except Exception as exc:  # noqa: BLE001
            errors.append(f'rosbags cannot deserialize the Rust bytes: {exc!r}')
        else:
            self.compare_message('msg', typename, decoded, value, errors)
        try:
            ours = bytes(self.store.serialize_cdr(self.build(Nodetype.NAME, typename, value), typename))
        except Exception as exc:  # noqa: BLE001
            errors.append(f'rosbags cannot serialize the JSON values: {exc!r}')
        else:
            if ours != raw:
                at = next((i for i, (a, b) in enumerate(zip(ours, raw)) if a != b), min(len(ours), len(raw)))
                errors.append(
                    f'bytes differ at offset {at} (incl. 4-byte header): rosbags {len(ours)} bytes '
                    f'{ours[at:at + 16].hex()}..., Rust {len(raw)} bytes {raw[at:at + 16].hex()}...')
        if 'full_definition' in case:
            self.check_full_definition(typename, case['full_definition'], errors)
        return errors


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--input', required=True, type=Path)
    ap.add_argument('--report', required=True, type=Path)
    ap.add_argument('--msg-dir', required=True, type=Path)
    ap.add_argument('--std-dir', required=True, type=Path)
    args = ap.parse_args()

    report: dict = {'types': {}, 'std_copies': {}, 'fatal': None}
    try:
        data = json.loads(args.input.read_text(encoding='utf-8'))
        checker = Checker(args.msg_dir, args.std_dir)
        report['std_copies'] = checker.check_std_copies()
        for name in data['types']:
            report['types'][name] = {'ok': True, 'cases': 0, 'errors': []}
        for case in data['cases']:
            entry = report['types'].setdefault(case['type'], {'ok': True, 'cases': 0, 'errors': []})
            entry['cases'] += 1
            for err in checker.check_case(case):
                entry['errors'].append(f"[{case['label']}] {err}")
        for name, entry in report['types'].items():
            if entry['cases'] == 0:
                entry['errors'].append('no sample value given')
            entry['ok'] = not entry['errors']
    except Exception:  # noqa: BLE001 - the report must say why
        report['fatal'] = traceback.format_exc()

    args.report.write_text(json.dumps(report, indent=2, ensure_ascii=False), encoding='utf-8')

    failed = 0
    for name, entry in report['types'].items():
        verdict = 'ok  ' if entry['ok'] else 'FAIL'
        print(f"{verdict} {name} ({entry['cases']} cases)")
        for err in entry['errors']:
            print(f'       {err}')
        failed += not entry['ok']
    for name, entry in report['std_copies'].items():
        verdict = 'same' if not entry['differences'] else 'DIFF'
        print(f"{verdict} {entry['file']} vs rosbags ROS2_JAZZY {name}")
        for d in entry['differences']:
            print(f'       {d}')
        failed += bool(entry['differences'])
    if report['fatal']:
        print(report['fatal'], file=sys.stderr)
        return 2
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
