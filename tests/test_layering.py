"""The direction of dependencies (../shared/DESIGN.md): perception imports no simulator, robot
model or behaviour tree; only executive imports py_trees; executive drives whatever World a
backend builds and imports nothing from sims."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FORBIDDEN = {
    "perception": ("pybullet", "pinocchio", "py_trees", "sims", "skills", "executive"),
    "skills": ("pybullet", "py_trees", "sims", "executive"),
    "sims": ("py_trees", "executive"),
    "executive": ("pybullet", "sims"),
}


def imported_roots(path: Path) -> set[str]:
    roots = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            roots.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            roots.add(node.module.split(".")[0])
    return roots


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_a_package_imports_nothing_it_must_not(package):
    crossings = {str(path.relative_to(ROOT)): sorted(imported_roots(path) & set(FORBIDDEN[package]))
                 for path in sorted((ROOT / package).rglob("*.py"))}
    assert not {path: roots for path, roots in crossings.items() if roots}
