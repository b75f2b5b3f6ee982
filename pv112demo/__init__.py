"""pv112demo: the Light & Material and Light Positioning tutors for PV112's lighting lecture.

Modules, in the direction data flows: :mod:`~pv112demo.scene` (what is lit),
:mod:`~pv112demo.materials`, :mod:`~pv112demo.normals`, :mod:`~pv112demo.meshes`,
:mod:`~pv112demo.shading` (the exact float64 equation), :mod:`pv112demo.gpu` (shaders that
mirror it), :mod:`pv112demo.ui` (the window).
"""

__version__ = "0.1.0"
