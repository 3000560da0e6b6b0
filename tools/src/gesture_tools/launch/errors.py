"""Errors of launching the services::

ServicesError       the launcher did not bring both services up
"""

from __future__ import annotations


class ServicesError(RuntimeError):
    """The launcher did not bring both services up; the message quotes the end of its log."""
