"""The blackboard keys are declared once: a node asking for another is refused, and what a node
reads and writes becomes its ports, remapped as BT.CPP writes them."""

import py_trees
import pytest

from executive.board import STEP_KEYS, logged_values, step_blackboard
from executive.btlog import tree_xml

pytestmark = pytest.mark.usefixtures("clean_blackboard")



def test_an_undeclared_key_is_refused_naming_the_declared_ones():
    with pytest.raises(KeyError, match="'thetta' is not declared.*declared: theta, epsilon"):
        step_blackboard(py_trees.behaviours.Success(name="node"), "scoop", reads=("thetta",))


def test_reads_and_writes_become_remapped_ports_and_only_logged_keys_are_logged():
    node = py_trees.behaviours.Success(name="node")
    board = step_blackboard(node, "scoop", reads=("theta", "/first/theta_learnt"), writes=("relation", "cannot_tell"))
    assert node.board_inputs == {"theta": "{scoop/theta}", "theta_learnt_from": "{first/theta_learnt}"}
    assert node.board_outputs == {"relation": "{scoop/relation}", "cannot_tell": "{scoop/cannot_tell}"}
    board.relation, board.cannot_tell = None, "egg is not in view"
    assert STEP_KEYS["relation"].logged and not STEP_KEYS["cannot_tell"].logged
    assert logged_values(["scoop", "lift"]) == {"scoop": {"relation": None}}


def test_exported_xml_declares_written_ports_as_outputs():
    nodes = [{"id": "n0", "name": "check", "type": "HierarchyCheck", "parent": None,
              "ports": {"step": "scoop", "attempt": "{scoop/attempt}", "relation": "{scoop/relation}"},
              "outputs": ["relation"]}]
    xml = tree_xml(nodes, "t")
    assert 'relation="{scoop/relation}"' in xml
    assert '<input_port name="attempt" />' in xml and '<output_port name="relation" />' in xml
    assert '<input_port name="relation" />' not in xml
