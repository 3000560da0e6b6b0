"""The avatar store: only built avatars are written, ids are never overwritten, no part files."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from animator.character.avatar_store import OWNERS_FILE, AvatarExistsError, AvatarStore
from animator.character.vrm_document import AvatarError, AvatarLimits


def test_a_second_save_under_an_id_is_refused_and_the_first_file_stays(
    tmp_path: Path, make_vrm: Callable[..., bytes]
) -> None:
    store = AvatarStore(tmp_path / "avatars", AvatarLimits())
    first, second = make_vrm(height_m=1.6), make_vrm(height_m=1.8)
    store.save("kim", first)
    with pytest.raises(AvatarExistsError):
        store.save("kim", second)
    assert store.path("kim").read_bytes() == first
    stored = sorted(p.name for p in store.root.iterdir() if not p.name.startswith(OWNERS_FILE))
    assert stored == ["kim.vrm"]  # no .part left (the owners' ledger aside)
    assert store.ids() == ("kim",)
    loaded = store.load("kim")
    assert loaded is not None and loaded.character.id == "kim"


def test_a_file_that_does_not_build_is_not_written(
    tmp_path: Path, make_vrm: Callable[..., bytes]
) -> None:
    store = AvatarStore(tmp_path / "avatars", AvatarLimits())
    with pytest.raises(AvatarError):
        store.save("bad", make_vrm(drop_bones=("head",)))
    assert not store.root.exists() or list(store.root.iterdir()) == []
    assert store.load("bad") is None
