"""Each workspace member declares what its src/ imports directly, and nothing it never imports.

The imports are read with `ast` from every module under the member's `src/`; an import name is
turned into its distribution by the installed metadata (`packages_distributions`).
"""

from __future__ import annotations

import ast
import re
import sys
import tomllib
from importlib.metadata import packages_distributions
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

USED_WITHOUT_IMPORT = {
    # FastAPI's form parser; the batch jobs' Redis broker and PostgreSQL store drivers, which
    # Celery and SQLAlchemy load by URL scheme.
    "nova": {"python-multipart", "redis", "psycopg"},
}
"""Declared on purpose although never imported."""


def _members() -> list[Path]:
    workspace = tomllib.loads((ROOT / "pyproject.toml").read_text("utf-8"))
    return [ROOT / member for member in workspace["tool"]["uv"]["workspace"]["members"]]


def _normalize(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _declared(member: Path) -> tuple[str, set[str]]:
    project = tomllib.loads((member / "pyproject.toml").read_text("utf-8"))["project"]
    names = {
        _normalize(re.split(r"[<>=!~;\[ ]", spec, maxsplit=1)[0])
        for spec in project.get("dependencies", [])
    }
    return project["name"], names


def _imported_top_levels(member: Path) -> set[str]:
    tops: set[str] = set()
    for path in (member / "src").rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text("utf-8"))):
            if isinstance(node, ast.Import):
                tops.update(alias.name.split(".")[0] for alias in node.names)
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                tops.add(node.module.split(".")[0])
    return tops - set(sys.stdlib_module_names) - {"__future__"}


def _own_packages(member: Path) -> set[str]:
    return {
        child.name
        for child in (member / "src").iterdir()
        if child.is_dir() and (child / "__init__.py").exists()
    }


@pytest.mark.parametrize("member", _members(), ids=lambda path: path.name)
def test_direct_imports_are_declared_and_declarations_imported(member: Path) -> None:
    name, declared = _declared(member)
    distributions = dict(packages_distributions())
    for other in _members():  # editable workspace members are missing from the metadata map
        for package in _own_packages(other):
            distributions[package] = [_declared(other)[0]]
    imported: set[str] = set()
    undeclared: dict[str, list[str]] = {}
    for top in sorted(_imported_top_levels(member) - _own_packages(member)):
        owners = {_normalize(owner) for owner in distributions.get(top, ())}
        assert owners, f"{member.name}: no installed distribution provides {top!r}"
        # A namespace shared by several distributions (mujoco 4: mujoco, mujoco-core, …) is
        # covered by declaring any one of them.
        if owners & declared:
            imported |= owners & declared
        else:
            undeclared[top] = sorted(owners)
    assert undeclared == {}, f"{name} imports but does not declare these"
    unused = declared - imported - USED_WITHOUT_IMPORT.get(name, set())
    assert unused == set(), f"{name} declares but never imports these"
