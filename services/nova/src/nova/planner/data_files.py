"""Reading the planner's packaged JSON data (`nova/data/...`); errors name the file."""

from __future__ import annotations

from importlib import resources

from nova.planner.errors import PlannerDataError


def data_path(relative_path: str) -> str:
    """How errors name a packaged file: `nova/data/<relative_path>`."""
    return f"nova/data/{relative_path}"


def read_data_text(relative_path: str) -> str:
    """The text of `nova/data/<relative_path>`.

    Raises:
        PlannerDataError: the file is missing.
    """
    resource = resources.files("nova").joinpath("data", *relative_path.split("/"))
    try:
        return resource.read_text("utf-8")
    except FileNotFoundError as error:
        raise PlannerDataError(
            data_path(relative_path), "(file)", "is missing from the package"
        ) from error


def data_files_in(relative_dir: str) -> tuple[str, ...]:
    """Names of the `.json` files in `nova/data/<relative_dir>`, sorted."""
    directory = resources.files("nova").joinpath("data", *relative_dir.split("/"))
    return tuple(sorted(item.name for item in directory.iterdir() if item.name.endswith(".json")))
