"""The profile store: ids, ETags, conditional writes, shipped profiles, atomicity."""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import pytest

from gesture_schemas.profile import GestureProfile
from nova.api.problem_map import NOVA_PROBLEMS
from nova.profile.builder import build_profile
from nova.profile.errors import (
    InvalidSpeakerIdError,
    PreconditionFailedError,
    ProfileBuildError,
    ShippedProfileError,
    SpeakerExistsError,
    UnknownSpeakerError,
)
from nova.profile.store import ProfileStore, if_match_allows, profile_bytes, strong_etag
from service_common.domain_errors import DomainError
from service_common.problems import problem_kind
from service_common.storage_errors import StorageFullError

from .fakes import TAGS, FakeAnalyzer, hand_corpus


def http_status(error: DomainError) -> int:
    """The status the API layer gives `error`."""
    return problem_kind(error, NOVA_PROBLEMS).status


def _profile(speaker: str = "alice", media_duration: float = 10.0) -> GestureProfile:
    corpus = hand_corpus().model_copy(update={"speaker": speaker, "media_duration": media_duration})
    return build_profile(corpus, analyzer=FakeAnalyzer(TAGS))


@pytest.fixture
def store(tmp_path: Path) -> ProfileStore:
    return ProfileStore(tmp_path / "profiles", {"shipped": _profile("shipped")})


def test_create_get_etag_summary(store: ProfileStore) -> None:
    assert store.ids() == ("shipped",)
    profile = _profile()
    etag = store.create(profile)
    path = store.directory / "alice.json"
    assert path.read_bytes() == profile_bytes(profile)
    assert etag == f'"{hashlib.sha256(path.read_bytes()).hexdigest()}"' == store.etag("alice")
    assert store.get("alice") == profile
    assert store.ids() == ("alice", "shipped")
    assert store.summary("alice").gesture_count == 5 and not store.summary("alice").shipped
    assert store.summary("shipped").shipped
    assert store.etag("shipped") == strong_etag(profile_bytes(_profile("shipped")))


def test_existing_id_conflicts_and_if_match_replaces(store: ProfileStore) -> None:
    etag = store.create(_profile())
    with pytest.raises(SpeakerExistsError) as caught:
        store.create(_profile(media_duration=12.0))
    assert http_status(caught.value) == 409 and etag in caught.value.detail
    new = _profile(media_duration=12.0)
    new_etag = store.replace(new, if_match=etag)
    assert new_etag != etag and store.get("alice") == new
    with pytest.raises(PreconditionFailedError) as stale:
        store.replace(_profile(media_duration=13.0), if_match=etag)
    assert http_status(stale.value) == 412
    assert store.get("alice") == new
    with pytest.raises(PreconditionFailedError):
        store.replace(_profile("bob"), if_match=etag)  # If-Match on an id that does not exist


def test_shipped_ids_cannot_be_overwritten(store: ProfileStore) -> None:
    for if_match in (None, "*", store.etag("shipped")):
        with pytest.raises(ShippedProfileError):
            store.save(_profile("shipped"), if_match=if_match)
    assert not (store.directory / "shipped.json").exists()


@pytest.mark.parametrize("bad", ["../etc", "Alice", "a/b", "a.b", "", "-x", "a" * 49, "a\x00"])
def test_speaker_ids_are_checked_against_the_strict_pattern(store: ProfileStore, bad: str) -> None:
    with pytest.raises(UnknownSpeakerError):
        store.get(bad)
    profile = _profile().model_copy(update={"speaker": bad})  # bypasses validation on purpose
    with pytest.raises(InvalidSpeakerIdError):
        store.create(profile)


def test_unknown_speaker_points_at_the_listing_without_enumerating_ids(
    store: ProfileStore,
) -> None:
    store.create(_profile())
    with pytest.raises(UnknownSpeakerError) as caught:
        store.get("carol")
    assert http_status(caught.value) == 404
    assert "valid" not in caught.value.extensions
    assert "alice" not in caught.value.detail and "GET /v1/speakers" in caught.value.detail


def test_failed_write_leaves_the_old_profile_and_no_temporary_files(
    store: ProfileStore, monkeypatch: pytest.MonkeyPatch
) -> None:
    etag = store.create(_profile())
    before = (store.directory / "alice.json").read_bytes()

    def broken_replace(src: object, dst: object) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", broken_replace)
    with pytest.raises(StorageFullError, match="profile store could not write") as raised:
        store.replace(_profile(media_duration=12.0), if_match=etag)
    assert isinstance(raised.value.__cause__, OSError)
    assert (store.directory / "alice.json").read_bytes() == before
    assert sorted(p.name for p in store.directory.iterdir()) == [
        ".lock",
        ".owners",
        ".owners.lock",
        "alice.json",
    ]


def test_failed_build_leaves_the_old_profile(store: ProfileStore) -> None:
    etag = store.create(_profile())
    before = (store.directory / "alice.json").read_bytes()
    broken = hand_corpus().model_copy(update={"speaker": "alice", "units": ()})
    broken = broken.model_copy(update={"phases": ()})
    with pytest.raises(ProfileBuildError):
        store.replace(build_profile(broken, analyzer=FakeAnalyzer(TAGS)), if_match=etag)
    assert (store.directory / "alice.json").read_bytes() == before


def test_if_match_comparison_is_strong() -> None:
    tag = '"abc"'
    assert if_match_allows('"abc"', tag) and if_match_allows('"x", "abc"', tag)
    assert if_match_allows("*", tag)
    assert not if_match_allows('W/"abc"', tag) and not if_match_allows('"abd"', tag)


def test_invalid_stored_file_is_reported(store: ProfileStore) -> None:
    store.directory.mkdir(parents=True, exist_ok=True)
    (store.directory / "zed.json").write_text("{}", "utf-8")
    from nova.profile.errors import ProfileDataError

    with pytest.raises(ProfileDataError, match=r"zed\.json"):
        store.get("zed")


def test_shipped_profiles_load_into_the_store(tmp_path: Path) -> None:
    from nova.profile.shipped import shipped_profiles

    shipped = shipped_profiles()
    store = ProfileStore(tmp_path, shipped)
    assert set(store.ids()) == set(shipped)
    for speaker in shipped:
        assert store.summary(speaker).shipped
        assert store.get(speaker).speaker == speaker
