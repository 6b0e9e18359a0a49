"""Starting the executive as a child process the way a terminal starts it."""

import signal


def sigint_as_from_a_terminal() -> None:
    """A Popen preexec_fn: SIGINT at its default disposition, as a program started from a terminal
    has it. A shell's background job inherits SIGINT ignored, and Python then never raises
    KeyboardInterrupt — a test that stops the child with SIGINT would pass or fail with how its
    own runner was started."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
