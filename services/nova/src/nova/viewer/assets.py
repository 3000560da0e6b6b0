"""Where the viewer's files live, and the safe lookup of one file below a root.

The viewer's own page and script are package data (`nova/viewer/static/`); three.js
(`build/three.module.js`, `examples/jsm/...`) comes from the npm package installed at bootstrap
(`npm ci` puts it in the repository's `node_modules/three`), found through
`NovaSettings.viewer_assets_dir`; three-vrm (`@pixiv/three-vrm`, `@pixiv/three-vrm-animation`,
their ES module builds in `lib/`) from the same `node_modules`, beside three.js. Nothing is
fetched from a CDN.
"""

from __future__ import annotations

from pathlib import Path
from typing import Final

STATIC_DIR: Final = Path(__file__).with_name("static")
"""The viewer's own HTML, JavaScript and CSS."""

THREE_ENTRY: Final = Path("build") / "three.module.js"
"""The file whose presence says the three.js package is installed."""

MEDIA_TYPES: Final = {
    ".html": "text/html; charset=utf-8",
    ".js": "text/javascript; charset=utf-8",
    ".mjs": "text/javascript; charset=utf-8",
    ".css": "text/css; charset=utf-8",
    ".json": "application/json",
}
"""Content types of the files the viewer serves; other suffixes are not served."""


def default_three_dir() -> Path:
    """`<repository>/node_modules/three` for a checkout (the package is installed editable)."""
    return Path(__file__).resolve().parents[5] / "node_modules" / "three"


VRM_MODULES: Final = {
    "three-vrm": "three-vrm.module.min.js",
    "three-vrm-animation": "three-vrm-animation.module.min.js",
}
"""The three-vrm packages (below `node_modules/@pixiv/`) the viewer imports, and their entry."""


def vrm_lib_dir(three_dir: Path, package: str) -> Path:
    """`lib/` of the three-vrm package `package`, beside three.js in the same node_modules."""
    return three_dir.parent / "@pixiv" / package / "lib"


def three_vrm_installed(three_dir: Path) -> bool:
    """Whether both three-vrm packages sit beside three.js (uploaded VRM avatars then play
    their .vrma with three-vrm; without them the viewer plays the avatar's .glb)."""
    return all((vrm_lib_dir(three_dir, p) / entry).is_file() for p, entry in VRM_MODULES.items())


def three_installed(three_dir: Path) -> bool:
    """Whether `three_dir` holds three.js's module build."""
    return (three_dir / THREE_ENTRY).is_file()


def file_below(root: Path, relative: str) -> Path | None:
    """The file `relative` below `root`, or None when it is missing, not servable or escapes
    `root` (`..`, absolute paths, symlinks out)."""
    if not relative or relative.startswith("/") or "\\" in relative:
        return None
    base = root.resolve()
    candidate = (base / relative).resolve()
    if not candidate.is_relative_to(base) or not candidate.is_file():
        return None
    if candidate.suffix not in MEDIA_TYPES:
        return None
    return candidate
