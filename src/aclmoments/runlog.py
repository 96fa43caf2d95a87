"""Logging for workflow scripts: everything, warnings included, goes to the rule's log file.

An expected input problem (:class:`aclmoments.errors.InputError`) that stops a script is logged
as one line, prefixed with the case id when the message lacks it, and without a traceback; the
script then exits with status 1 and Snakemake reports the failed job and its log. Any other
exception is logged with its traceback (a bug to report).
"""

from __future__ import annotations

import logging
import sys

from .errors import InputError


def _job_case() -> str | None:
    """The ``case`` wildcard of the Snakemake job running this script, if any."""
    job = getattr(sys.modules.get("__main__"), "snakemake", None)
    wildcards = getattr(job, "wildcards", None)
    try:
        return str(wildcards["case"]) if "case" in wildcards.keys() else None
    except (KeyError, TypeError, AttributeError):
        return None


def input_error_message(error: BaseException, case: str | None) -> str:
    """One line for an input error: the case id (when the message lacks it) and the message."""
    text = " ".join(str(error).split())
    if case and f"case {case}" not in text and f"case {case!r}" not in text:
        text = f"case {case}: {text}"
    return text


def configure(
    log_path: str | None, level: int = logging.INFO, case: str | None = None
) -> logging.Logger:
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
    case = case or _job_case()

    def log_uncaught(kind, value, trace):
        if isinstance(value, InputError):
            logger.error("%s", input_error_message(value, case))
            return
        logger.critical("stopped by an error", exc_info=(kind, value, trace))

    sys.excepthook = log_uncaught
    return logger
