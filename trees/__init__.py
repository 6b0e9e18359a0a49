"""The shipped YAML: operation templates (``ops/``), tasks (``tasks/``) and the JSON Schemas
editors complete them from (``schemas/``). A package only so that an installed wheel carries
them: ``DIRECTORY`` is where they are, in a clone or in site-packages alike."""

from pathlib import Path

DIRECTORY = Path(__file__).resolve().parent
OPS_DIRECTORY = DIRECTORY / "ops"
TASKS_DIRECTORY = DIRECTORY / "tasks"
SCHEMAS_DIRECTORY = DIRECTORY / "schemas"


def shipped_tasks() -> dict[str, Path]:
    """The shipped tasks by name (the file's stem): what ``executive run NAME`` finds from any folder."""
    return {path.stem: path for path in sorted(TASKS_DIRECTORY.glob("*.yaml"))}
