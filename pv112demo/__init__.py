"""pv112demo: the Light & Material and Light Positioning tutors for PV112's lighting lecture.

Modules, in the direction data flows: :mod:`~pv112demo.scene` (what is lit),
:mod:`~pv112demo.materials`, :mod:`~pv112demo.normals`, :mod:`~pv112demo.meshes`,
:mod:`~pv112demo.shading` (the exact float64 equation), :mod:`pv112demo.gpu` (shaders that
mirror it), :mod:`pv112demo.ui` (the window).
"""

from importlib import metadata

try:  # the one home of the version is pyproject.toml, read back from the installed metadata
    __version__ = metadata.version("pv112demo")
except metadata.PackageNotFoundError:  # a source tree that was never installed
    __version__ = "unknown (not installed: pip install -e .)"
