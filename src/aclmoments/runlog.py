"""Logging for workflow scripts: everything, warnings included, goes to the rule's log file."""

from __future__ import annotations

import logging
import sys


def configure(log_path: str | None, level: int = logging.INFO) -> logging.Logger:
    """Send the package's log records and Python warnings to ``log_path`` (and stderr)."""
    handlers: list[logging.Handler] = [logging.StreamHandler(sys.stderr)]
    if log_path:
        handlers.append(logging.FileHandler(log_path, mode="w"))
    logging.basicConfig(
        level=level,
        format="%(asctime)s %(levelname)s %(name)s: %(message)s",
        handlers=handlers,
        force=True,
    )
    logging.captureWarnings(True)
    logger = logging.getLogger("aclmoments")

    def log_uncaught(kind, value, trace):
        logger.critical("stopped by an error", exc_info=(kind, value, trace))

    sys.excepthook = log_uncaught
    return logger
