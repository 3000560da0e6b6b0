"""A client generated from each service's `/openapi.json` builds and type-checks.

openapi-typescript (npm, the root package.json) turns each document into TypeScript types; the
typed usage files in `clients/` call the documented routes through openapi-fetch; `tsc --strict
--noEmit` must accept them. Their `@ts-expect-error` lines are calls the contract forbids: tsc
fails on such a directive when the call it marks compiles, so types that lost their shape (an
`any` from a broken schema) fail the build too. A document that openapi-typescript cannot read
(a dangling `$ref`) fails at generation. Properties with a default stay optional in the types
(`--default-non-nullable false`): a client may leave them out of a request.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path
from typing import Any

import pytest

from animator.api.app import create_app as create_animator
from animator.settings import AnimatorSettings
from nova.api.app import create_app as create_nova
from nova.settings import NovaSettings

REPO_ROOT = Path(__file__).resolve().parents[2]
NODE_MODULES = REPO_ROOT / "node_modules"
CLIENTS = Path(__file__).with_name("clients")
GENERATOR = NODE_MODULES / ".bin" / "openapi-typescript"
TSC = NODE_MODULES / ".bin" / "tsc"


def _documents() -> dict[str, dict[str, Any]]:
    return {
        "nova": create_nova(NovaSettings()).openapi(),
        "animator": create_animator(AnimatorSettings()).openapi(),
    }


@pytest.fixture(scope="module")
def tools() -> None:
    missing = [str(p) for p in (GENERATOR, TSC) if not p.exists()]
    if shutil.which("node") is None or missing:
        reason = f"node or the npm tools are missing ({', '.join(missing) or 'node'}); run `npm ci`"
        if os.environ.get("CI"):
            pytest.fail(reason)
        pytest.skip(reason)


def _run(command: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        command, cwd=cwd, capture_output=True, text=True, check=False, timeout=300
    )


def _tsconfig(files: list[str]) -> dict[str, Any]:
    return {
        "compilerOptions": {
            "strict": True,
            "noEmit": True,
            "target": "es2022",
            "lib": ["es2022", "dom"],
            "module": "esnext",
            "moduleResolution": "bundler",
            # Our .ts files are all checked; the .d.ts of TypeScript and openapi-fetch are not ours.
            "skipLibCheck": True,
            "noUncheckedIndexedAccess": True,
            "types": [],
            "paths": {"openapi-fetch": [str(NODE_MODULES / "openapi-fetch")]},
        },
        "files": files,
    }


def test_generated_typescript_clients_type_check(tools: None, tmp_path: Path) -> None:
    files = []
    for name, document in _documents().items():
        source = tmp_path / f"{name}.json"
        source.write_text(json.dumps(document), encoding="utf-8")
        generated = _run(
            [str(GENERATOR), str(source), "-o", f"{name}.ts", "--default-non-nullable", "false"],
            tmp_path,
        )
        assert generated.returncode == 0, generated.stdout + generated.stderr
        assert "export interface paths" in (tmp_path / f"{name}.ts").read_text("utf-8")
        shutil.copy(CLIENTS / f"{name}_usage.ts", tmp_path)
        files += [f"{name}.ts", f"{name}_usage.ts"]
    (tmp_path / "tsconfig.json").write_text(json.dumps(_tsconfig(files)), encoding="utf-8")
    checked = _run([str(TSC), "-p", "tsconfig.json"], tmp_path)
    assert checked.returncode == 0, checked.stdout + checked.stderr
