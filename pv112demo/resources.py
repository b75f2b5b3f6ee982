"""Where the app's own files are: shaders, demo scenes, models, data, lessons, exercises.

In a checkout (run from the source tree, or installed editable) they are the source tree's
folders: ``shaders/``, ``assets/scenes/``, ``assets/models/``, ``assets/lessons/``,
``assets/exercises/`` beside the package, so an edit shows at once and each git worktree uses
its own. An installed wheel carries copies inside the package (``pv112demo/shaders/`` ...),
put there by ``setup.py``'s build step, which reads :data:`RESOURCES` too; they are found with
:mod:`importlib.resources`.

This module imports nothing of pv112demo (``setup.py`` loads it on its own at build time).
"""

from __future__ import annotations

from pathlib import Path

#: Each resource folder: name -> (its folder in the source tree, relative to the checkout;
#: its folder in the installed package, relative to ``pv112demo/``).
RESOURCES: dict[str, tuple[str, str]] = {
    "shaders": ("shaders", "shaders"),
    "scenes": ("assets/scenes", "assets/scenes"),
    "models": ("assets/models", "assets/models"),
    "lessons": ("assets/lessons", "assets/lessons"),
    "exercises": ("assets/exercises", "assets/exercises"),
    "data": ("pv112demo/data", "data"),
}

#: The checkout this package is part of, if it is one (its pyproject.toml names pv112demo).
_CHECKOUT = Path(__file__).resolve().parents[1]


def in_checkout() -> bool:
    """Whether this copy of pv112demo runs from its source tree (not an installed wheel)."""
    project = _CHECKOUT / "pyproject.toml"
    try:
        return project.is_file() and 'name = "pv112demo"' in project.read_text("utf-8")
    except OSError:
        return False


def resource_dir(name: str) -> Path:
    """The folder of a resource (a key of :data:`RESOURCES`).

    Raises:
        FileNotFoundError: neither the source tree nor the package has it (a broken install).
    """
    source, packaged = RESOURCES[name]
    if in_checkout():
        folder = _CHECKOUT / source
    else:
        # An installed wheel is a folder on disk, so the Traversable is a real path.
        # (Imported here: a checkout's start does without it and what it imports.)
        from importlib import resources

        folder = Path(str(resources.files("pv112demo").joinpath(packaged)))
    if not folder.is_dir():
        raise FileNotFoundError(f"pv112demo's {name} folder is missing ({folder}): reinstall "
                                "pv112demo")
    return folder


SHADER_DIR = resource_dir("shaders")
SCENES_DIR = resource_dir("scenes")
MODELS_DIR = resource_dir("models")
DATA_DIR = resource_dir("data")
LESSONS_DIR = resource_dir("lessons")
EXERCISES_DIR = resource_dir("exercises")
