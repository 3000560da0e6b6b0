"""How deep a JSON text nests, found on the raw bytes before any parser sees them.

Python's `json` recurses once per level and fails with RecursionError near 1,000 levels;
pydantic's parser has its own limit. `JsonDepthScanner` reads the body piece by piece as it
arrives and raises `JsonTooDeepError` as soon as the nesting of arrays and objects passes the
limit. Only the structural characters are visited (a regular expression finds them), strings are
skipped with their escapes, and the scanner keeps its state between pieces, so a body split at
any byte is judged the same. Bytes that are not JSON at all are left to the parser to reject.
"""

from __future__ import annotations

import re

_STRUCTURAL = re.compile(rb'[\[\]{}"\\]')


class JsonTooDeepError(ValueError):
    """The JSON text nests deeper than `limit`; `offset` is the byte where it did."""

    def __init__(self, limit: int, offset: int) -> None:
        super().__init__(f"JSON nested deeper than {limit} levels at byte {offset}")
        self.limit = limit
        self.offset = offset


class JsonDepthScanner:
    """Feed it the pieces of a JSON text in order; `feed` raises JsonTooDeepError."""

    def __init__(self, max_depth: int) -> None:
        if max_depth < 1:
            raise ValueError(f"max_depth must be >= 1, got {max_depth}")
        self.max_depth = max_depth
        self.depth = 0
        self.deepest = 0
        self._in_string = False
        self._escape_pending = False
        self._offset = 0

    def feed(self, data: bytes) -> None:
        """Scan the next piece of the text."""
        skip_until = 1 if self._escape_pending else 0
        self._escape_pending = False
        for match in _STRUCTURAL.finditer(data):
            index = match.start()
            if index < skip_until:
                continue
            char = data[index]
            if self._in_string:
                if char == 0x5C:  # backslash: the next byte is escaped, whatever it is
                    if index + 1 >= len(data):
                        self._escape_pending = True
                    skip_until = index + 2
                elif char == 0x22:
                    self._in_string = False
                continue
            if char == 0x22:
                self._in_string = True
            elif char in (0x5B, 0x7B):
                self.depth += 1
                if self.depth > self.max_depth:
                    raise JsonTooDeepError(self.max_depth, self._offset + index)
                self.deepest = max(self.deepest, self.depth)
            elif char in (0x5D, 0x7D):
                self.depth -= 1
        self._offset += len(data)


def json_depth(data: bytes, max_depth: int = 10_000) -> int:
    """The deepest nesting in `data` (JsonTooDeepError beyond `max_depth`)."""
    scanner = JsonDepthScanner(max_depth)
    scanner.feed(data)
    return scanner.deepest
