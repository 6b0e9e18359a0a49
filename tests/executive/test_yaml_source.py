"""executive.yaml_source: bounded parsing (alias bombs, control characters) and the merge key."""

import time

import pytest

from executive.errors import TaskFileError
from executive.yaml_source import MAX_NODES, load_located


def _alias_bomb(levels: int) -> str:
    """Each level a list of nine aliases of the one before: 9**levels leaves from a few hundred bytes."""
    lines = ['l0: &l0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    for level in range(1, levels):
        lines.append(f"l{level}: &l{level} [" + ", ".join([f"*l{level - 1}"] * 9) + "]")
    return "\n".join(lines) + "\n"


def test_an_alias_bomb_is_refused_in_under_a_second_with_its_place(tmp_path):
    bomb = tmp_path / "bomb.yaml"
    bomb.write_text(_alias_bomb(9))  # 9**9 = 387 million nodes if expanded
    assert len(bomb.read_bytes()) < 700
    started = time.process_time()
    with pytest.raises(TaskFileError, match=f"expands past {MAX_NODES} nodes") as refused:
        load_located(bomb)
    assert time.process_time() - started < 1.0
    assert refused.value.path == str(bomb) and refused.value.line >= 1


def test_a_document_just_under_the_limit_still_loads(tmp_path):
    ok = tmp_path / "ok.yaml"
    ok.write_text(_alias_bomb(4))  # 9**4 = 6561 leaves
    assert len(load_located(ok).value["l3"].value) == 9


@pytest.mark.parametrize("character, column", [("\x00", 8), ("\x07", 8), ("\x9b", 8)])
def test_control_characters_are_refused_at_their_place(tmp_path, character, column):
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"format: x\ntask: a{character}b\n", encoding="utf-8")
    with pytest.raises(TaskFileError, match=f"control character U\\+{ord(character):04X}") as refused:
        load_located(bad)
    assert (refused.value.line, refused.value.column) == (2, column)


def test_tabs_and_windows_line_ends_are_not_control_characters(tmp_path):
    fine = tmp_path / "fine.yaml"
    fine.write_bytes(b"a: 1\r\nb: 'x\ty'\r\n")
    assert load_located(fine).value["b"].value == "x\ty"


def test_the_merge_key_supplies_the_keys_a_mapping_does_not_write(tmp_path):
    merged = tmp_path / "merged.yaml"
    merged.write_text("defaults: &defaults {eta: 1.0, max_attempts: 5}\n"
                      "more: &more {delta0_m: 0.005, eta: 9.0}\n"
                      "params:\n  <<: [*defaults, *more]\n  max_attempts: 3\n")
    params = load_located(merged).value["params"].value
    assert {key: value.value for key, value in params.items()} == {"max_attempts": 3, "eta": 1.0, "delta0_m": 0.005}
    assert params["eta"].line == 1  # an error about a merged value points where it was written


def test_the_merge_key_refuses_anything_but_mappings(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("params:\n  <<: [1, 2]\n")
    with pytest.raises(TaskFileError, match="merge key << takes a mapping"):
        load_located(bad)
