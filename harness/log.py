"""The `tracer` command's messages through `logging`: `-q` fewer, `-v` more.

Results (tables, verdicts, what changed) are printed on stdout; what a command
tells along the way (each reference saved, where a reference was read) goes to
the logger `tracer` on stderr: INFO by default, WARNING and above with `-q`,
DEBUG too with `-v`.
"""

from __future__ import annotations

import logging
import sys
import warnings

LOGGER = "tracer"
# -q -> WARNING, none -> INFO, -v -> DEBUG.
_LEVELS = {-1: logging.WARNING, 0: logging.INFO, 1: logging.DEBUG}


def setup_logging(verbosity: int) -> None:
    """Send the `tracer` logger to stderr at the level of `verbosity` (-1, 0 or 1)."""
    logger = logging.getLogger(LOGGER)
    logger.setLevel(_LEVELS[max(-1, min(1, verbosity))])
    for handler in list(logger.handlers):
        logger.removeHandler(handler)
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("tracer: %(message)s"))
    logger.addHandler(handler)
    logger.propagate = False
    warnings.formatwarning = _one_line_warning


def _one_line_warning(message, category, filename, lineno, line=None) -> str:
    """A warning as the command line shows it: one line, no source location (the
    message names the file and key it is about)."""
    return f"tracer: warning: {' '.join(str(message).split())}\n"
