"""Errors of the evaluation::

EvaluationError                 root: the evaluation cannot run as asked
└── EvaluationDataError         a packaged data file or an evaluation text is invalid
                                (names the file and the entry)

The services of the timing part failing to start is `gesture_tools.launch.errors.ServicesError`.
"""

from __future__ import annotations


class EvaluationError(Exception):
    """The evaluation cannot run as asked; the message says why and what would work."""


class EvaluationDataError(EvaluationError):
    """A packaged data file or an evaluation text is invalid."""
