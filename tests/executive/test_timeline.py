"""A log's timeline: a node keeps its last logged status until a later tick changes it, and the
events and blackboard are replayed up to the tick asked for."""

from executive.timeline import timeline_from_records

HEADER = {"task": "t", "tree": [{"id": "n0", "name": "root", "type": "Sequence", "parent": None},
                                {"id": "n1", "name": "leaf", "type": "SkillAction", "parent": "n0"}]}


def tick(number, nodes, events=(), board=None):
    return {"tick": number, "time_s": number / 10, "nodes": nodes, "events": list(events),
            "blackboard": board or {}}


TICKS = [tick(1, [["n1", "RUNNING", "moving"], ["n0", "RUNNING", ""]], board={"s": {"attempt": 1}}),
         tick(2, [["n1", "RUNNING", "moving"], ["n0", "RUNNING", ""]], board={"s": {"attempt": 1}}),
         tick(3, [["n1", "SUCCESS", "done"], ["n0", "RUNNING", ""]], events=[{"event": "check", "step": "s"}],
              board={"s": {"attempt": 2}}),
         tick(4, [["n0", "SUCCESS", "all done"]])]


def test_a_node_keeps_its_status_until_a_tick_changes_it():
    timeline = timeline_from_records(HEADER, TICKS, None)
    assert timeline.state_at("n1", 2).status == "RUNNING"
    assert timeline.state_at("n1", 4).status == "SUCCESS"  # not visited at tick 4: as it was
    assert timeline.state_at("n0", 3).status == "RUNNING" and timeline.state_at("n0", 4).message == "all done"
    assert timeline.state_at("n1", 0).status == "INVALID"  # before it first ran


def test_only_changes_are_stored():
    timeline = timeline_from_records(HEADER, TICKS, None)
    assert [c.tick for c in timeline.changes["n1"]] == [1, 3]
    assert [c.tick for c in timeline.changes["n0"]] == [1, 4]
    assert [at for at, _ in timeline.blackboard] == [1, 3, 4]


def test_events_and_blackboard_replay_up_to_the_tick():
    timeline = timeline_from_records(HEADER, TICKS, None)
    assert timeline.events_until(2) == [] and len(timeline.events_until(3)) == 1
    assert timeline.blackboard_at(2) == {"s": {"attempt": 1}}
    assert timeline.blackboard_at(3) == {"s": {"attempt": 2}}
