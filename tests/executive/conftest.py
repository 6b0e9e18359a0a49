"""Fixtures the executive's tests share."""

import py_trees
import pytest


@pytest.fixture
def clean_blackboard():
    """py_trees' blackboard is one store per process: a test that builds nodes starts and ends
    with it empty (use it with ``pytestmark = pytest.mark.usefixtures("clean_blackboard")``)."""
    py_trees.blackboard.Blackboard.clear()
    yield
    py_trees.blackboard.Blackboard.clear()
