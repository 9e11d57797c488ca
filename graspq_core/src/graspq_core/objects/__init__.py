"""Object library: built-in and user meshes with their physical properties.

>>> from graspq_core.objects import load_object
>>> obj = load_object('bottle', variant='heavy')
>>> round(obj.mass, 4)
0.7265
"""

from graspq_core.objects.library import BUILTINS, VARIANTS, builtin_mesh, list_objects, load_object
from graspq_core.objects.model import ObjectModel, make_object

__all__ = ['BUILTINS', 'VARIANTS', 'ObjectModel', 'builtin_mesh', 'list_objects', 'load_object',
           'make_object']
