"""Errors in tree and task files, located at a file, line and column.

Every problem a user can make in a YAML file ends as a TaskFileError, printed by the command
line as ``PATH:LINE:COL: message`` with exit code 2 and no traceback. Messages name the valid
choices, and the closest one when a name looks mistyped.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class TaskFileError(Exception):
    """A problem at a place in a file. line and column count from 1."""

    def __init__(self, path: str, line: int, column: int, message: str) -> None:
        self.path, self.line, self.column, self.message = str(path), line, column, message
        super().__init__(f"{self.path}:{line}:{column}: {message}")


def choices_hint(name: object, choices: Iterable[str]) -> str:
    """' (did you mean 'x'?); valid: a, b, c' for a name that is not among the choices."""
    valid = sorted(choices)
    close = difflib.get_close_matches(str(name), valid, n=1)
    guess = f" (did you mean {close[0]!r}?)" if close else ""
    return f"{guess}; valid: {', '.join(valid) if valid else '(none)'}"
