"""Load a shatter mesh sequence (Render/Mesh export = ply) into Blender as an
animation: one object per frame, shown at its own frame only (keyframed
visibility, so it renders in the viewport, in background renders and on a
farm without add-ons), the pieces' material colours as a colour attribute
and the piece id as an integer face attribute ("piece"; "particle" is 1 on
debris faces).

    blender --python scripts/blender_import.py -- OUTPUT/meshes [--fps 25]
        [--every N] [--smooth] [--save scene.blend]

The PLY files are read here (binary little-endian, the layout
render/mesh_export.h writes), not through Blender's PLY importer, whose
operator name and attribute handling changed between Blender 3 and 4.
Units: metres, as the simulation; z up, as Blender.
"""
import os
import re
import struct
import sys

import bpy

PLY_TYPES = {"char": "b", "uchar": "B", "short": "h", "ushort": "H", "int": "i",
             "uint": "I", "float": "f", "double": "d", "int8": "b", "uint8": "B",
             "int16": "h", "uint16": "H", "int32": "i", "uint32": "I",
             "float32": "f", "float64": "d"}


def read_ply(path):
    """Vertices, normals, colours (0..1), faces, piece ids, particle flags."""
    with open(path, "rb") as f:
        if f.readline().strip() != b"ply":
            raise ValueError(path + ": not a PLY file")
        elements, fmt = [], None
        while True:
            line = f.readline().decode("ascii").split()
            if not line:
                continue
            if line[0] == "format":
                fmt = line[1]
            elif line[0] == "element":
                elements.append((line[1], int(line[2]), []))
            elif line[0] == "property":
                elements[-1][2].append(line[1:])
            elif line[0] == "end_header":
                break
        if fmt != "binary_little_endian":
            raise ValueError(path + ": only binary_little_endian PLY is read")
        out = {"v": [], "n": [], "c": [], "f": [], "piece": [], "particle": []}
        for name, count, props in elements:
            if name == "vertex":
                names = [p[-1] for p in props]
                rec = struct.Struct("<" + "".join(PLY_TYPES[p[0]] for p in props))
                data = f.read(rec.size * count)
                for k in range(count):
                    r = dict(zip(names, rec.unpack_from(data, k * rec.size)))
                    out["v"].append((r["x"], r["y"], r["z"]))
                    if "nx" in r:
                        out["n"].append((r["nx"], r["ny"], r["nz"]))
                    if "red" in r:
                        out["c"].append((r["red"] / 255, r["green"] / 255, r["blue"] / 255, 1))
            elif name == "face":
                for k in range(count):
                    face = []
                    for p in props:
                        if p[0] == "list":
                            n = struct.unpack("<" + PLY_TYPES[p[1]],
                                              f.read(struct.calcsize(PLY_TYPES[p[1]])))[0]
                            t = PLY_TYPES[p[2]]
                            face = struct.unpack("<%d%s" % (n, t), f.read(n * struct.calcsize(t)))
                        else:
                            t = PLY_TYPES[p[0]]
                            value = struct.unpack("<" + t, f.read(struct.calcsize(t)))[0]
                            if p[1] in ("piece", "particle"):
                                out[p[1]].append(value)
                    out["f"].append(face)
            else:
                raise ValueError(path + ": unexpected element " + name)
        return out


def material():
    """A Principled material coloured by the 'Col' attribute."""
    mat = bpy.data.materials.get("shatter") or bpy.data.materials.new("shatter")
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    bsdf = nodes.get("Principled BSDF")
    attr = nodes.new("ShaderNodeAttribute")
    attr.attribute_name = "Col"
    links.new(attr.outputs["Color"], bsdf.inputs["Base Color"])
    bsdf.inputs["Roughness"].default_value = 0.35
    return mat


def key_visibility(obj, frame):
    """Visible at @p frame only."""
    for f, hidden in ((frame - 1, True), (frame, False), (frame + 1, True)):
        obj.hide_viewport = obj.hide_render = hidden
        obj.keyframe_insert("hide_viewport", frame=f)
        obj.keyframe_insert("hide_render", frame=f)
    if obj.animation_data and obj.animation_data.action:
        for fc in obj.animation_data.action.fcurves:
            for kp in fc.keyframe_points:
                kp.interpolation = "CONSTANT"


def main(argv):
    args = argv[argv.index("--") + 1:] if "--" in argv else []
    if not args:
        raise SystemExit(__doc__)
    folder, fps, every, smooth, save = args[0], 25, 1, False, None
    k = 1
    while k < len(args):
        if args[k] == "--fps":
            fps, k = int(args[k + 1]), k + 2
        elif args[k] == "--every":
            every, k = int(args[k + 1]), k + 2
        elif args[k] == "--smooth":
            smooth, k = True, k + 1
        elif args[k] == "--save":
            save, k = args[k + 1], k + 2
        else:
            raise SystemExit("unknown option " + args[k] + "\n" + __doc__)
    files = sorted(f for f in os.listdir(folder) if re.match(r"frame_\d+\.ply$", f))
    if not files:
        raise SystemExit(folder + ": no frame_NNNN.ply (set Render/Mesh export = ply)")
    files = files[::every]
    collection = bpy.data.collections.new("shatter")
    bpy.context.scene.collection.children.link(collection)
    mat = material()
    for frame, name in enumerate(files, start=1):
        d = read_ply(os.path.join(folder, name))
        mesh = bpy.data.meshes.new(name[:-4])
        mesh.from_pydata(d["v"], [], d["f"])
        mesh.update()
        if d["c"]:
            col = mesh.color_attributes.new("Col", "FLOAT_COLOR", "POINT")
            col.data.foreach_set("color", [x for c in d["c"] for x in c])
        for attr in ("piece", "particle"):
            if d[attr]:
                a = mesh.attributes.new(attr, "INT", "FACE")
                a.data.foreach_set("value", d[attr])
        mesh.polygons.foreach_set("use_smooth", [smooth] * len(mesh.polygons))
        mesh.materials.append(mat)
        obj = bpy.data.objects.new(name[:-4], mesh)
        collection.objects.link(obj)
        key_visibility(obj, frame)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, len(files)
    scene.render.fps = fps
    print("shatter: %d frames from %s" % (len(files), folder))
    if save:
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(save))


main(sys.argv)
