"""Same request (and seed) -> the same bytes from POST /v1/scripts in two fresh processes.

Each child process builds the app, loads the planner tests' hand-written profile into its store,
and prints the SHA-256 of three responses: with a seed, without one (the seed is the request's
hash), and the text form. The children run with different PYTHONHASHSEEDs, so anything that
leaned on set or dict-of-str iteration order, or on state left by an earlier request, shows.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

from gesture_tools.synthetic.speech import bench_speech

PROFILE_FILE = Path(__file__).parents[1] / "planner" / "data" / "profile_small.json"
DIGEST_LINE = re.compile(r"^[0-9a-f]{64} \d+$")

CHILD = """
import asyncio, hashlib, json, sys, tempfile
from pathlib import Path
import httpx
from gesture_schemas.profile import GestureProfile
from nova.api.app import create_app
from nova.profile.store import ProfileStore
from nova.settings import NovaSettings

profile_file, body_file = sys.argv[1], sys.argv[2]
body = json.loads(Path(body_file).read_text("utf-8"))

async def main() -> None:
    data = Path(tempfile.mkdtemp())
    app = create_app(NovaSettings(data_dir=data))
    profile = GestureProfile.model_validate_json(Path(profile_file).read_text("utf-8"))
    transport = httpx.ASGITransport(app=app)
    async with app.router.lifespan_context(app):
        app.state.profile_store = ProfileStore(data / "store", {"fixture": profile})
        async with httpx.AsyncClient(transport=transport, base_url="http://nova") as client:
            unseeded = {k: v for k, v in body.items() if k != "seed"}
            requests = [
                (body, {}),
                (unseeded, {}),
                (body, {"Accept": "text/x-gesture-script"}),
            ]
            for document, headers in requests:
                response = await client.post("/v1/scripts", json=document, headers=headers)
                assert response.status_code == 200, response.text
                print(hashlib.sha256(response.content).hexdigest(), len(response.content))

asyncio.run(main())
"""


def test_same_request_gives_the_same_bytes_in_fresh_processes(tmp_path: Path) -> None:
    body = {
        "speaker": "fixture",
        "speech": bench_speech().model_dump(mode="json"),
        "seed": 31,
        "options": {"selection": "sample"},
    }
    body_file = tmp_path / "body.json"
    body_file.write_text(json.dumps(body), encoding="utf-8")
    children = [
        subprocess.Popen(
            [sys.executable, "-c", CHILD, str(PROFILE_FILE), str(body_file)],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env={**os.environ, "PYTHONHASHSEED": hash_seed},
        )
        for hash_seed in ("1", "2")
    ]  # run side by side: each spends seconds importing and loading the analyzer
    outputs = []
    for child in children:
        stdout, stderr = child.communicate(timeout=120)
        assert child.returncode == 0, stderr
        outputs.append([line for line in stdout.splitlines() if DIGEST_LINE.match(line)])
    assert len(outputs[0]) == 3 and outputs[0] == outputs[1]
    digests = [line.split()[0] for line in outputs[0]]
    assert len(set(digests)) == 3  # seeded, hashed seed and text form all differ
    assert all(int(line.split()[1]) > 1000 for line in outputs[0])
