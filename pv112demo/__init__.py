"""pv112demo: the Light & Material and Light Positioning tutors for PV112's lighting lecture.

Modules, in the direction data flows: :mod:`~pv112demo.scene` (what is lit),
:mod:`~pv112demo.materials`, :mod:`~pv112demo.normals`, :mod:`~pv112demo.meshes`,
:mod:`~pv112demo.shading` (the exact float64 equation), :mod:`pv112demo.gpu` (shaders that
mirror it), :mod:`pv112demo.ui` (the window).
"""


def __getattr__(name: str) -> str:
    # ``__version__``, read when first asked for (``--version``): importlib.metadata and what
    # it imports (email, zipfile, csv) cost the window's start some 30 ms otherwise.
    if name != "__version__":
        raise AttributeError(f"module 'pv112demo' has no attribute {name!r}")
    from importlib import metadata

    try:  # the one home of the version is pyproject.toml, read back from the installed metadata
        version = metadata.version("pv112demo")
    except metadata.PackageNotFoundError:  # a source tree that was never installed
        version = "unknown (not installed: pip install -e .)"
    globals()["__version__"] = version
    return version
