"""Where the API documentation pages find Swagger UI and ReDoc, and which of their files they serve.

The assets come from the npm packages `swagger-ui-dist` and `redoc` (the root `package.json`,
installed by `npm ci` at bootstrap), laid out as npm lays out `node_modules`::

    <docs_assets_dir>/swagger-ui-dist/swagger-ui-bundle.js, swagger-ui.css, favicon-32x32.png
    <docs_assets_dir>/redoc/bundles/redoc.standalone.js

`docs_assets_dir` is a setting (`NOVA_DOCS_ASSETS_DIR`, `ANIMATOR_DOCS_ASSETS_DIR`); its default
is the `node_modules` of the checkout this package runs from. A container image copies those two
package folders and sets the variable. The two small start-up scripts of the pages are this
package's own files (`service_common/docs_static/`). This module imports nothing from FastAPI.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Final

OWN_STATIC_DIR: Final = Path(__file__).with_name("docs_static")
"""The pages' own scripts, shipped inside this package."""

NPM_FILES: Final[dict[str, tuple[str, ...]]] = {
    "swagger-ui-bundle.js": ("swagger-ui-dist", "swagger-ui-bundle.js"),
    "swagger-ui.css": ("swagger-ui-dist", "swagger-ui.css"),
    "favicon-32x32.png": ("swagger-ui-dist", "favicon-32x32.png"),
    "favicon-16x16.png": ("swagger-ui-dist", "favicon-16x16.png"),
    "redoc.standalone.js": ("redoc", "bundles", "redoc.standalone.js"),
}
"""Served name -> path under `docs_assets_dir`; nothing else of node_modules is served."""

OWN_FILES: Final = ("swagger-init.js", "redoc-init.js")
"""Served name of each file in `OWN_STATIC_DIR`."""

SWAGGER_FILES: Final = ("swagger-ui-bundle.js", "swagger-ui.css", "favicon-32x32.png")
"""What /docs needs."""
REDOC_FILES: Final = ("redoc.standalone.js", "favicon-32x32.png")
"""What /redoc needs."""

INSTALL_HINT: Final = "run `npm ci` in the repository root (or `make bootstrap`)"


def default_docs_assets_dir() -> Path:
    """The `node_modules` beside the nearest `package.json` above this file, for a checkout.

    Installed outside a checkout (a wheel in site-packages) there is none; then it is
    `./node_modules`, and the setting should name the real folder.
    """
    for folder in Path(__file__).resolve().parents:
        if (folder / "package.json").is_file():
            return folder / "node_modules"
    return Path("node_modules")


@dataclass(frozen=True)
class DocsAssets:
    """The asset files of the docs pages under `root` (a `node_modules` layout)."""

    root: Path

    def path(self, name: str) -> Path | None:
        """The file served as `name`, or None when `name` is not one of ours."""
        if name in NPM_FILES:
            return self.root.joinpath(*NPM_FILES[name])
        if name in OWN_FILES:
            return OWN_STATIC_DIR / name
        return None

    def missing(self, names: tuple[str, ...]) -> tuple[Path, ...]:
        """The files among `names` that are not there (absolute paths)."""
        paths = (self.path(name) for name in names)
        return tuple(p.absolute() for p in paths if p is not None and not p.is_file())
