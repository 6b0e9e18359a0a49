"""The attempts table pairs each attempt with the check it ended on, and with none when its
skill failed before the check — also when a group redid the step and its attempts count again."""

from executive.inspection import attempts_table


def attempt(number, relation, outcome="retry"):
    return {"event": "attempt", "step": "scoop", "attempt": number, "theta": [0.0], "epsilon": 0.0,
            "relation": relation, "outcome": outcome}


def check(number, frame):
    return {"event": "check", "step": "scoop", "attempt": number, "delta_m": [0.01],
            "ground_truth": {"relation": "one_way_down"}, "frame": frame}


def test_an_attempt_without_a_check_shows_no_earlier_checks_frame():
    ticks = [{"events": [check(1, "check_0001.png"), attempt(1, "independent")]},
             {"events": [check(2, "check_0002.png"), attempt(2, "one_way_down", "goal reached")]},
             # the group redoes the step: attempt 1 is checked, attempt 2's skill fails
             {"events": [check(1, "check_0003.png"), attempt(1, "independent")]},
             {"events": [attempt(2, None)]}]
    rows = attempts_table(ticks)
    assert [row.split("frame ")[-1] if "frame" in row else None for row in rows] == \
        ["check_0001.png", "check_0002.png", "check_0003.png", None]
    assert "truth=-" in rows[3]
