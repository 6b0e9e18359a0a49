"""The shipped YAML: operation templates (``ops/``), tasks (``tasks/``), scenes (``scenes/``) and the JSON Schemas
editors complete them from (``schemas/``). A package only so that an installed wheel carries
them: ``DIRECTORY`` is where they are, in a clone or in site-packages alike."""

from pathlib import Path

DIRECTORY = Path(__file__).resolve().parent
OPS_DIRECTORY = DIRECTORY / "ops"
TASKS_DIRECTORY = DIRECTORY / "tasks"
SCENES_DIRECTORY = DIRECTORY / "scenes"
SUBTREES_DIRECTORY = DIRECTORY / "subtrees"
SCHEMAS_DIRECTORY = DIRECTORY / "schemas"


def shipped_tasks() -> dict[str, Path]:
    """The shipped tasks by name (the file's stem): what ``executive run NAME`` finds from any folder."""
    return {path.stem: path for path in sorted(TASKS_DIRECTORY.glob("*.yaml"))}


def shipped_scenes() -> dict[str, Path]:
    """The shipped scenes by name (the file's stem): what a task's ``scene: NAME`` finds."""
    return {path.stem: path for path in sorted(SCENES_DIRECTORY.glob("*.yaml"))}


def shipped_subtrees() -> dict[str, Path]:
    """The shipped subtrees by name (the file's stem): what a task's ``subtree: {file: NAME}`` finds."""
    return {path.stem: path for path in sorted(SUBTREES_DIRECTORY.glob("*.yaml"))}
