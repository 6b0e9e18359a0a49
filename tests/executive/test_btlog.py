"""Groot2 interop: the FileLogger2 bytes checked against BT.CPP 4's layout by a reader written
here from the layout alone, a golden file, and a real run whose root ends as its outcome."""

import struct
import subprocess
import sys
import xml.etree.ElementTree as ElementTree
from pathlib import Path

from executive.btlog import btlog_bytes, read_btlog
from executive.timeline import load_timeline, timeline_from_records

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = Path(__file__).parent / "data" / "tiny.btlog"

TREE = [{"id": "n0", "name": "task", "type": "Sequence", "parent": None, "ports": {}},
        {"id": "n1", "name": "cover (Op.1)", "type": "PolicyLoop", "parent": "n0",
         "ports": {"step": "cover", "algorithm": "alg1", "max_attempts": "5"}},
        {"id": "n2", "name": "cover: place_lid", "type": "SkillAction", "parent": "n1",
         "ports": {"step": "cover", "skill": "place_lid"}}]
TICKS = [{"tick": 1, "time_s": 0.25, "nodes": [["n2", "RUNNING", ""], ["n1", "RUNNING", ""], ["n0", "RUNNING", ""]]},
         {"tick": 2, "time_s": 0.5, "nodes": [["n2", "SUCCESS", ""], ["n1", "RUNNING", ""], ["n0", "RUNNING", ""]]},
         {"tick": 3, "time_s": 0.75,
          "nodes": [["n2", "INVALID", ""], ["n1", "RUNNING", "again"], ["n0", "RUNNING", ""]]},
         {"tick": 4, "time_s": 1.0, "nodes": [["n2", "SUCCESS", ""], ["n1", "SUCCESS", ""], ["n0", "SUCCESS", ""]]}]


def parse_by_layout(data: bytes):
    """18 bytes magic, 1 byte version, int32 length, XML, int64 t0, 9-byte records."""
    assert data[:18] == b"BTCPP4-FileLogger2" and data[18] == 1
    (length,) = struct.unpack("<i", data[19:23])
    xml = data[23:23 + length].decode("utf-8")
    (t0,) = struct.unpack("<q", data[23 + length:31 + length])
    body = data[31 + length:]
    assert len(body) % 9 == 0
    records = [(int.from_bytes(body[i:i + 6], "little"), struct.unpack("<H", body[i + 6:i + 8])[0], body[i + 8])
               for i in range(0, len(body), 9)]
    return xml, t0, records


def tiny_bytes() -> bytes:
    return btlog_bytes(timeline_from_records({"task": "task", "tree": TREE}, TICKS, None))


def test_records_follow_the_layout_parents_start_before_children_end_after():
    xml, t0, records = parse_by_layout(tiny_bytes())
    assert t0 == 0
    assert records == [(250_000, 1, 1), (250_000, 2, 1), (250_000, 3, 1),  # root, loop, skill start
                       (500_000, 3, 2),  # the skill succeeds
                       (750_000, 3, 0),  # reset for the next attempt: IDLE
                       (1_000_000, 3, 2), (1_000_000, 2, 2), (1_000_000, 1, 2)]  # ends, children first


def test_xml_gives_every_node_a_uid_and_declares_the_custom_types():
    root = ElementTree.fromstring(parse_by_layout(tiny_bytes())[0])
    assert root.tag == "root" and root.get("BTCPP_format") == "4"
    tree = root.find("BehaviorTree")
    assert tree.get("ID") == "task" and tree.get("_fullpath") == ""
    nodes = list(tree.iter())[1:]
    assert [(n.tag, n.get("_uid")) for n in nodes] == [("Sequence", "1"), ("PolicyLoop", "2"), ("SkillAction", "3")]
    assert nodes[2].get("skill") == "place_lid"
    model = {(e.tag, e.get("ID")): sorted(p.get("name") for p in e) for e in root.find("TreeNodesModel")}
    assert model == {("Decorator", "PolicyLoop"): ["algorithm", "max_attempts", "step"],
                     ("Action", "SkillAction"): ["skill", "step"]}  # Sequence is BT.CPP's own


def test_the_golden_file_is_what_we_write_and_reads_back():
    assert tiny_bytes() == GOLDEN.read_bytes()
    log = read_btlog(GOLDEN.read_bytes())
    xml, t0, records = parse_by_layout(GOLDEN.read_bytes())
    assert log.xml == xml and log.t0_us == t0
    assert [(r.time_us, r.uid, r.status) for r in log.records] == \
        [(t, uid, ["IDLE", "RUNNING", "SUCCESS", "FAILURE"][s]) for t, uid, s in records]


def test_a_runs_root_ends_as_the_run_did(lid_run, tmp_path):
    out = tmp_path / "run.btlog"
    result = subprocess.run([sys.executable, "-m", "executive", "export", str(lid_run.log_path), "--format", "btlog",
                             "-o", str(out)], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    xml, _, records = parse_by_layout(out.read_bytes())
    uids = {int(e.get("_uid")) for e in ElementTree.fromstring(xml).find("BehaviorTree").iter() if e.get("_uid")}
    assert uids == set(range(1, len(load_timeline(lid_run.log_path).nodes) + 1))
    assert {uid for _, uid, _ in records} <= uids
    root_statuses = [status for _, uid, status in records if uid == 1]
    assert lid_run.status == "success" and root_statuses[-1] == 2
    times = [t for t, _, _ in records]
    assert times == sorted(times)


def test_a_task_exports_as_xml_without_running(tmp_path):
    result = subprocess.run([sys.executable, "-m", "executive", "export", "trees/tasks/serve_egg.yaml",
                             "--format", "xml"], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    tree = ElementTree.fromstring(result.stdout).find("BehaviorTree")
    uids = [e.get("_uid") for e in tree.iter() if e.get("_uid")]
    assert uids == [str(i) for i in range(1, len(uids) + 1)] and len(uids) > 20
    assert tree.find(".//RetryUntilSuccessful").get("num_attempts") == "3"


def test_a_task_file_cannot_export_as_btlog(tmp_path):
    result = subprocess.run([sys.executable, "-m", "executive", "export", "trees/tasks/serve_egg.yaml",
                             "--format", "btlog"], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert "--format xml" in result.stderr
