"""BehaviorTree.CPP 4 interop: the tree as BT.CPP XML, and a run as a FileLogger2 (.btlog) file
that Groot2 replays node by node.

FileLogger2 layout (as ``bt_file_logger_v2.cpp`` writes it; all integers little-endian)::

    18 bytes  b"BTCPP4-FileLogger2"   (no NUL)
     1 byte   version, 0x01
     4 bytes  int32 N, then N bytes: the tree as UTF-8 XML
     8 bytes  int64 t0 [µs since the epoch]
    then 9-byte records, no footer:
     6 bytes  µs since t0 (the low 48 bits)
     2 bytes  uint16 node uid (``_uid`` in the XML, from 1 in creation order)
     1 byte   the node's *new* status: 0 IDLE, 1 RUNNING, 2 SUCCESS, 3 FAILURE, 4 SKIPPED

Our runs are in simulated time: t0 is 0 and each record's time is the tick's simulated time, so
a replay's clock reads seconds since the run started. py_trees' INVALID (not running, reset) is
BT.CPP's IDLE. Within a tick, resets come first, then nodes starting (a parent before its
children, as BT.CPP logs them), then nodes ending (children before their parent).
"""

from __future__ import annotations

import struct
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass
from pathlib import Path

from executive.timeline import Timeline

MAGIC = b"BTCPP4-FileLogger2"
VERSION = 1
STATUS_CODES = {"INVALID": 0, "RUNNING": 1, "SUCCESS": 2, "FAILURE": 3}
STATUS_NAMES = {0: "IDLE", 1: "RUNNING", 2: "SUCCESS", 3: "FAILURE", 4: "SKIPPED"}
_RECORD = struct.Struct("<6sHB")

# Our node types as BT.CPP node types: (element/ID, category, built into BT.CPP).
NODE_MODELS: dict[str, tuple[str, str, bool]] = {
    "Sequence": ("Sequence", "Control", True),
    "Selector": ("Fallback", "Control", True),
    "Parallel": ("Parallel", "Control", True),
    "GroupRetry": ("RetryUntilSuccessful", "Decorator", True),
    "PolicyLoop": ("PolicyLoop", "Decorator", False),
    "SkillAction": ("SkillAction", "Action", False),
    "RecoveryAction": ("RecoveryAction", "Action", False),
    "Look": ("Look", "Action", False),
    "HierarchyCheck": ("HierarchyCheck", "Condition", False),
    "Condition": ("HierarchyCondition", "Condition", False),
    "AccompanyCheck": ("AccompanyCheck", "Condition", False),
}


class BtlogError(Exception):
    """Bytes that are not a FileLogger2 file; says where they stop making sense."""


@dataclass(frozen=True)
class BtlogRecord:
    time_us: int
    uid: int
    status: str  # IDLE, RUNNING, SUCCESS, FAILURE or SKIPPED


@dataclass(frozen=True)
class Btlog:
    xml: str
    t0_us: int
    records: tuple[BtlogRecord, ...]


def _model(node_type: str, has_children: bool) -> tuple[str, str, bool]:
    return NODE_MODELS.get(node_type, (node_type, "Control" if has_children else "Action", False))


def tree_xml(nodes: list[dict], tree_id: str) -> str:
    """BT.CPP 4 XML of a logged tree (nodes depth first from the root, as the log's header has
    them): ``_uid`` k+1 for the k-th node, its ports as attributes, and a TreeNodesModel that
    declares every node type BT.CPP does not know."""
    root = ElementTree.Element("root", BTCPP_format="4", main_tree_to_execute=tree_id)
    tree = ElementTree.SubElement(root, "BehaviorTree", ID=tree_id, _fullpath="")
    parents = {node["parent"] for node in nodes}
    elements: dict[str, ElementTree.Element] = {}
    models: dict[str, tuple[str, set[str], set[str]]] = {}
    for uid, node in enumerate(nodes, 1):
        element_id, category, builtin = _model(node["type"], node["id"] in parents)
        ports = {name: str(value) for name, value in node.get("ports", {}).items()}
        parent = tree if node["parent"] is None else elements[node["parent"]]
        elements[node["id"]] = ElementTree.SubElement(parent, element_id,
                                                      {"name": node["name"], "_uid": str(uid), **ports})
        if not builtin:
            _, inputs, outputs = models.setdefault(element_id, (category, set(), set()))
            outputs.update(node.get("outputs", []))
            inputs.update(ports)
    model = ElementTree.SubElement(root, "TreeNodesModel")
    for element_id, (category, inputs, outputs) in sorted(models.items()):
        declared = ElementTree.SubElement(model, category, ID=element_id)
        for port in sorted(inputs - outputs):
            ElementTree.SubElement(declared, "input_port", name=port)
        for port in sorted(outputs):
            ElementTree.SubElement(declared, "output_port", name=port)
    ElementTree.indent(root)
    return ElementTree.tostring(root, encoding="unicode", xml_declaration=False)


def btlog_bytes(timeline: Timeline) -> bytes:
    """The run as a FileLogger2 file (layout in the module's docstring)."""
    xml = tree_xml(timeline.nodes, timeline.header["task"]).encode("utf-8")
    order = {node["id"]: index for index, node in enumerate(timeline.nodes)}
    time_by_tick = dict(zip(timeline.ticks, timeline.times_s))
    by_tick: dict[int, list[tuple[int, str, str]]] = {}
    for node_id, history in timeline.changes.items():
        previous, tick, nth = "INVALID", None, 0
        for change in history:
            nth = nth + 1 if change.tick == tick else 0
            tick = change.tick
            if change.status != previous:
                by_tick.setdefault(change.tick, []).append((nth, node_id, change.status))
                previous = change.status

    def emitted_order(item: tuple[int, str, str]) -> tuple[int, int, int]:
        """A node's later changes in a tick after every node's first (a check's FAILURE, then
        its reset); among those, resets, then starts parent first, then ends children first."""
        nth, node_id, status = item
        if status == "RUNNING":
            return nth, 1, order[node_id]
        return nth, (0 if status == "INVALID" else 2), -order[node_id]

    out = bytearray(MAGIC + bytes([VERSION]) + struct.pack("<i", len(xml)) + xml + struct.pack("<q", 0))
    for tick in sorted(by_tick):
        time_us = max(0, round(time_by_tick.get(tick, 0.0) * 1e6)) & ((1 << 48) - 1)
        for _, node_id, status in sorted(by_tick[tick], key=emitted_order):
            out += _RECORD.pack(time_us.to_bytes(6, "little"), order[node_id] + 1, STATUS_CODES[status])
    return bytes(out)


def read_btlog(data: bytes) -> Btlog:
    """Parse a FileLogger2 file; BtlogError names the byte offset where it goes wrong."""
    if data[:len(MAGIC)] != MAGIC:
        raise BtlogError(f"offset 0: not a FileLogger2 file (want {MAGIC.decode()!r})")
    offset = len(MAGIC)
    if len(data) < offset + 5 or data[offset] != VERSION:
        raise BtlogError(f"offset {offset}: unknown version (want {VERSION})")
    (length,) = struct.unpack_from("<i", data, offset + 1)
    offset += 5
    if length < 0 or offset + length + 8 > len(data):
        raise BtlogError(f"offset {offset - 4}: XML length {length} runs past the end ({len(data)} bytes)")
    xml = data[offset:offset + length].decode("utf-8")
    offset += length
    (t0_us,) = struct.unpack_from("<q", data, offset)
    offset += 8
    if (len(data) - offset) % _RECORD.size:
        raise BtlogError(f"offset {offset}: {len(data) - offset} bytes of records is not a whole number "
                         f"of {_RECORD.size}-byte records")
    records = []
    for start in range(offset, len(data), _RECORD.size):
        time_bytes, uid, status = _RECORD.unpack_from(data, start)
        if status not in STATUS_NAMES:
            raise BtlogError(f"offset {start + 8}: status {status} (valid: {sorted(STATUS_NAMES)})")
        records.append(BtlogRecord(int.from_bytes(time_bytes, "little"), uid, STATUS_NAMES[status]))
    return Btlog(xml=xml, t0_us=t0_us, records=tuple(records))


def write_btlog(timeline: Timeline, path: Path) -> Path:
    path = Path(path)
    path.write_bytes(btlog_bytes(timeline))
    return path
