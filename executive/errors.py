"""Errors in tree and task files, located at a file, line and column.

Every problem a user can make in a YAML file ends as a TaskFileError, printed by the command
line as ``PATH:LINE:COL: message`` with exit code 2 and no traceback. Messages name the valid
choices, and the closest one when a name looks mistyped.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Iterable
from typing import TypeVar

T = TypeVar("T")
MAX_ERRORS_PER_FILE = 20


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


class TaskFileErrors(TaskFileError):
    """Several problems found in one pass over a file (and the files it includes), in order;
    printed one per line. Placed, for code that wants one place, at the first."""

    def __init__(self, errors: list[TaskFileError]) -> None:
        first = errors[0]
        super().__init__(first.path, first.line, first.column, first.message)
        self.errors = errors

    def __str__(self) -> str:
        return "\n".join(str(error) for error in self.errors)


class ErrorCollector:
    """Goes on past an error in one part of a file to report those of the others: ``attempt``
    runs a part and keeps its error; ``raise_any`` raises what was kept. Stops (raises) at
    MAX_ERRORS_PER_FILE, saying so."""

    def __init__(self) -> None:
        self.errors: list[TaskFileError] = []
        self.full = False

    def attempt(self, part: Callable[..., T], *args) -> T | None:
        try:
            return part(*args)
        except TaskFileError as error:
            if self.full:  # the collector's own stop, passing through an enclosing attempt
                raise
            self._keep(error.errors if isinstance(error, TaskFileErrors) else [error])
        return None

    def _keep(self, errors: list[TaskFileError]) -> None:
        for error in errors:
            if len(self.errors) == MAX_ERRORS_PER_FILE:
                self.full = True
                last = self.errors[-1]
                stop = TaskFileError(last.path, last.line, last.column, f"stopped after {MAX_ERRORS_PER_FILE} errors")
                raise TaskFileErrors(_in_file_order(self.errors) + [stop])
            self.errors.append(error)

    def raise_any(self) -> None:
        errors = _in_file_order(self.errors)
        if errors:
            raise TaskFileErrors(errors) if len(errors) > 1 else errors[0]


def _in_file_order(errors: list[TaskFileError]) -> list[TaskFileError]:
    return sorted(errors, key=lambda error: (error.path, error.line, error.column))
