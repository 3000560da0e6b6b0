"""The animator's settings, read from `ANIMATOR_*` environment variables when instantiated."""

from __future__ import annotations

import os
from pathlib import Path

from pydantic import Field
from pydantic_settings import SettingsConfigDict

from service_common.lane_spec import LaneSpec
from service_common.ownership import Quota
from service_common.settings import ServiceSettings, cpu_count


def default_data_dir() -> Path:
    """`$XDG_STATE_HOME/animator`, else `~/.local/state/animator`, else `./var/animator`."""
    state_home = os.environ.get("XDG_STATE_HOME")
    if state_home:
        return Path(state_home) / "animator"
    try:
        return Path.home() / ".local" / "state" / "animator"
    except RuntimeError:
        return Path("var") / "animator"


class AnimatorSettings(ServiceSettings):
    """`ANIMATOR_HOST`, `ANIMATOR_PORT`, `ANIMATOR_MAX_BODY_BYTES`, `ANIMATOR_LOG_LEVEL`,
    `ANIMATOR_MAX_CLIP_S`, `ANIMATOR_MAX_DYNAMIC_CLIP_S`, `ANIMATOR_MAX_VIDEO_S`,
    `ANIMATOR_MAX_VIDEO_FRAMES`, `ANIMATOR_DATA_DIR`, `ANIMATOR_MAX_AVATAR_BYTES`,
    `ANIMATOR_MAX_AVATAR_VERTICES`, `ANIMATOR_MAX_AVATAR_JOINTS`, `ANIMATOR_MAX_AVATAR_ACCESSORS`,
    the quotas `ANIMATOR_MAX_AVATARS_PER_KEY`, `ANIMATOR_MAX_AVATAR_BYTES_PER_KEY`,
    the work lanes' `ANIMATOR_LANE_THREADS`, `ANIMATOR_KINEMATIC_QUEUE`,
    `ANIMATOR_DYNAMIC_QUEUE`, `ANIMATOR_RENDER_QUEUE`, and those of every service
    (`service_common.settings`)."""

    model_config = SettingsConfigDict(env_prefix="ANIMATOR_")

    port: int = Field(default=8002, ge=0, le=65535, description="TCP port to listen on.")
    max_clip_s: float = Field(
        default=600.0,
        gt=0,
        allow_inf_nan=False,
        description="Longest clip realized kinematically, in seconds.",
    )
    max_dynamic_clip_s: float = Field(
        default=120.0,
        gt=0,
        allow_inf_nan=False,
        description="Longest clip simulated in MuJoCo (mode dynamic), in seconds.",
    )
    max_video_s: float = Field(
        default=60.0,
        gt=0,
        allow_inf_nan=False,
        description=(
            "Longest clip rendered as mp4, in seconds: software rendering takes about as long "
            "as the clip plays, so longer videos would hold a worker for minutes."
        ),
    )
    max_video_frames: int = Field(
        default=1800,
        gt=0,
        description="Most frames in one mp4 (duration × fps; 60 s at 30 fps): rendering costs "
        "per frame, so 120 fps renders four times as long as 30 fps.",
    )
    lane_threads: int | None = Field(
        default=None,
        ge=1,
        le=64,
        description="Threads of the kinematic and the dynamic lane in each worker; default the "
        "cores divided by the workers (at least 1). The render lane has one (OSMesa renders one "
        "frame at a time per process).",
    )
    kinematic_queue: int = Field(
        default=2, ge=0, le=1000, description="Kinematic clips waiting per worker beyond that."
    )
    dynamic_queue: int = Field(
        default=1, ge=0, le=1000, description="Simulated clips waiting per worker."
    )
    render_nice: int = Field(
        default=10,
        ge=0,
        le=19,
        description="Niceness added to render threads (Linux, per thread), so kinematic and "
        "dynamic clips are not slowed by renders; on a machine busy with other programs, "
        "renders then get little CPU (0 turns it off).",
    )
    render_queue: int = Field(
        default=1, ge=0, le=1000, description="png/mp4 renders waiting per worker."
    )

    def lanes(self) -> tuple[LaneSpec, ...]:
        """The work lanes of each worker: kinematic, dynamic and render."""
        threads = self.lane_threads or max(1, cpu_count() // self.workers)
        return (
            LaneSpec("kinematic", threads, self.kinematic_queue),
            LaneSpec("dynamic", threads, self.dynamic_queue, retry_after_s=2.0),
            LaneSpec("render", 1, self.render_queue, retry_after_s=5.0, nice=self.render_nice),
        )

    data_dir: Path = Field(
        default_factory=default_data_dir,
        description="Writable directory for the animator's state (uploaded avatars below).",
    )
    max_avatar_bytes: int = Field(
        default=30 * 1024 * 1024,
        gt=0,
        description="Largest .vrm that POST /v1/characters accepts (the body limit of that "
        "route is this plus 64 KiB for the multipart envelope).",
    )
    max_avatar_vertices: int = Field(
        default=1_000_000, gt=0, description="Most mesh vertices in an uploaded avatar."
    )
    max_avatar_joints: int = Field(
        default=1024, gt=0, description="Most skin joints in an uploaded avatar."
    )
    max_avatar_accessors: int = Field(
        default=8192, gt=0, description="Most glTF accessors in an uploaded avatar."
    )

    max_avatars_per_key: int = Field(
        default=20, ge=1, description="Uploaded avatars one API key may store."
    )
    max_avatar_bytes_per_key: int = Field(
        default=300_000_000, ge=1, description="Bytes of uploaded avatars one API key may store."
    )

    def avatar_quota(self) -> Quota:
        return Quota(
            self.max_avatars_per_key,
            self.max_avatar_bytes_per_key,
            count_setting="ANIMATOR_MAX_AVATARS_PER_KEY",
            bytes_setting="ANIMATOR_MAX_AVATAR_BYTES_PER_KEY",
        )

    @property
    def avatar_dir(self) -> Path:
        """Where uploaded avatars are stored: `<data_dir>/avatars`."""
        return self.data_dir / "avatars"
