# Imports a .glb in Blender (headless: blender -b --python THIS -- FILE.glb) and prints one JSON
# line: {"shape_keys": [names without Blender's "Basis"]} of the first mesh that has shape keys.
import json
import sys

import bpy
import numpy

# Debian 12 pairs Blender 3.4, whose glTF importer still uses numpy's `np.bool`, with numpy 1.24,
# which removed that alias (AttributeError in set_poly_smoothing): give it back, as numpy's
# deprecation note says, the builtin bool.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

path = sys.argv[sys.argv.index("--") + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=path)
names = []
for obj in bpy.data.objects:
    keys = obj.data.shape_keys if obj.type == "MESH" else None
    if keys:
        names = [k.name for k in keys.key_blocks if k.name != "Basis"]
        break
print("ORIS " + json.dumps({"shape_keys": names}))
