"""`NOVA_RESULTS_URL` alone chooses the result store; a URL of another form is refused at
start, naming the forms that work."""

from __future__ import annotations

from pathlib import Path

import pytest
from pydantic import ValidationError

from nova.jobs.results import open_result_store
from nova.jobs.results_files import FileResultStore
from nova.jobs.results_s3 import S3ResultStore
from nova.jobs.settings import JobSettings, ResultsInBucket, ResultsInFiles


def test_unset_or_empty_is_the_data_dirs_folder(tmp_path: Path) -> None:
    for url in (None, ""):
        settings = JobSettings(data_dir=tmp_path, results_url=url)
        assert settings.results_location == ResultsInFiles(tmp_path / "job-results")
        assert isinstance(open_result_store(settings), FileResultStore)


def test_a_file_url_is_that_folder(tmp_path: Path) -> None:
    settings = JobSettings(data_dir=tmp_path, results_url="file:///mnt/shared/results")
    assert settings.results_location == ResultsInFiles(Path("/mnt/shared/results"))


@pytest.mark.parametrize(
    ("url", "bucket", "prefix"),
    [
        ("s3://clips", "clips", ""),
        ("s3://clips/jobs/", "clips", "jobs/"),
        ("s3://c/a/b", "c", "a/b/"),
    ],
)
def test_an_s3_url_is_a_bucket_and_prefix(
    tmp_path: Path, url: str, bucket: str, prefix: str
) -> None:
    settings = JobSettings(data_dir=tmp_path, results_url=url, s3_endpoint_url="http://127.0.0.1:9")
    assert settings.results_location == ResultsInBucket(bucket, prefix)
    store = open_result_store(settings)  # builds a client; nothing is contacted yet
    assert isinstance(store, S3ResultStore)
    assert (store.bucket, store.prefix) == (bucket, prefix)


@pytest.mark.parametrize(
    "url", ["https://bucket.example/x", "file://relative/path", "s3:///no-bucket", "/plain/path"]
)
def test_another_form_is_refused_naming_the_forms(tmp_path: Path, url: str) -> None:
    with pytest.raises(ValidationError, match=r"file:///absolute/folder.*s3://bucket"):
        JobSettings(data_dir=tmp_path, results_url=url)


def test_s3_keys_go_together(tmp_path: Path) -> None:
    with pytest.raises(ValidationError, match="go together"):
        JobSettings(data_dir=tmp_path, s3_access_key_id="id-only")
    empty = JobSettings(data_dir=tmp_path, s3_access_key_id="", s3_secret_access_key="")
    assert empty.s3_access_key_id is None and empty.s3_secret_access_key is None
