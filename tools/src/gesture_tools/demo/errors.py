"""Errors raised by the demo-corpus generator.

::

    DemoError                                  root of every error raised by gesture_tools.demo
    ├── DemoDataError(DemoError, ValueError)   an authored file under gesture_tools/demo/data is
    │                                          invalid: the message names the file and entry
    ├── DemoTextError(DemoError, ValueError)   a monologue text cannot be parsed: the message
    │                                          names the file and the line
    └── DemoBuildError(DemoError, RuntimeError)  the targets cannot be met with this text and
                                               seed: the message says which and what to change
"""

from __future__ import annotations


class DemoError(Exception):
    """Root of the errors raised by :mod:`gesture_tools.demo`."""


class DemoDataError(DemoError, ValueError):
    """An authored data file of the generator is malformed or inconsistent with the targets."""


class DemoTextError(DemoError, ValueError):
    """A monologue text file does not follow the format of :mod:`gesture_tools.demo.texts`."""


class DemoBuildError(DemoError, RuntimeError):
    """Generation cannot meet a target (too few tagged words, infeasible lexeme counts, ...)."""
