# Blender Cycles twin of bench/cycles/cornell-box.json, for bench/cycles_vs_candela.sh.
#
#   blender -b --factory-startup -P bench/cycles/cornell_box.py -- \
#       OBJ OUT.exr WIDTH HEIGHT SPP MAX_BOUNCES THREADS
#
# Builds the scene from the OBJ/MTL itself (no importer, so no axis conversion: Candela's y-up
# coordinates are used as they are and only the camera's orientation matters): every material a
# Diffuse BSDF of colour Kd, every material with Ke > 0 also an Emission of colour Ke and
# strength 1 on its front face and 0 on its back (radiance Ke from the front, as Candela's ke),
# duplicated faces dropped (see below), a black world, Candela's camera (position, look_at,
# up, vertical field of view). Cycles on the CPU with no denoising, no adaptive sampling, no
# clamping, a 1-pixel box filter (Candela's default), MAX_BOUNCES bounces (Cycles' count: 0 =
# direct light only, i.e. Candela's render.path.max_depth − 1), linear float EXR out. Prints
# "cycles-render-seconds S" (the time of bpy.ops.render.render alone, without start-up or
# scene building).
import math
import os
import sys
import time

import bpy
import mathutils

argv = sys.argv[sys.argv.index("--") + 1:]
obj_path, out_path = argv[0], argv[1]
width, height, spp, bounces, threads = (int(a) for a in argv[2:7])
CAMERA = {"position": (0, 1, 3.9), "look_at": (0, 1, 0), "up": (0, 1, 0), "fov": 37}


def read_mtl(path):
    mats, cur = {}, None
    with open(path) as f:
        for line in f:
            w = line.split()
            if not w or w[0].startswith("#"):
                continue
            if w[0] == "newmtl":
                cur = w[1]
                mats[cur] = {"Kd": (0.8, 0.8, 0.8), "Ke": (0, 0, 0)}
            elif cur and w[0] in ("Kd", "Ke"):
                mats[cur][w[0]] = tuple(float(x) for x in w[1:4])
    return mats


def read_obj(path):
    verts, faces, mtllib, cur = [], [], None, None
    with open(path) as f:
        for line in f:
            w = line.split()
            if not w or w[0].startswith("#"):
                continue
            if w[0] == "v":
                verts.append(tuple(float(x) for x in w[1:4]))
            elif w[0] == "f":
                idx = [int(t.split("/")[0]) for t in w[1:]]
                faces.append(([i - 1 if i > 0 else len(verts) + i for i in idx], cur))
            elif w[0] == "usemtl":
                cur = w[1]
            elif w[0] == "mtllib":
                mtllib = " ".join(w[1:])
    return verts, faces, mtllib


bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene

verts, faces, mtllib = read_obj(obj_path)
# McGuire's boxes list one side face twice (each box's "bottom" indexes a side face): two
# coincident faces shadow each other in Cycles (a shadow ray leaving one hits the other), which
# Candela's ray offsets avoid. The copy adds nothing to the scene, so it is dropped here.
seen, unique = set(), []
for f, m in faces:
    key = frozenset(verts[i] for i in f)
    if key not in seen:
        seen.add(key)
        unique.append((f, m))
faces = unique
mtl = read_mtl(os.path.join(os.path.dirname(obj_path), mtllib)) if mtllib else {}
names = sorted({m for _, m in faces if m})
mesh = bpy.data.meshes.new("cornell")
mesh.from_pydata(verts, [], [f for f, _ in faces])
for name in names:
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    nt = m.node_tree
    nt.nodes.clear()
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    diffuse = nt.nodes.new("ShaderNodeBsdfDiffuse")
    kd = mtl.get(name, {}).get("Kd", (0.8, 0.8, 0.8))
    ke = mtl.get(name, {}).get("Ke", (0, 0, 0))
    diffuse.inputs["Color"].default_value = (*kd, 1)
    diffuse.inputs["Roughness"].default_value = 0  # Lambert
    if max(ke) > 0:
        # Emission from the front face only (Candela's convention, DESIGN.md "Emitters"; Cycles
        # emits from both faces): strength 1 − Backfacing.
        emit = nt.nodes.new("ShaderNodeEmission")
        emit.inputs["Color"].default_value = (*ke, 1)
        geometry = nt.nodes.new("ShaderNodeNewGeometry")
        front = nt.nodes.new("ShaderNodeMath")
        front.operation = "SUBTRACT"
        front.inputs[0].default_value = 1
        nt.links.new(geometry.outputs["Backfacing"], front.inputs[1])
        nt.links.new(front.outputs[0], emit.inputs["Strength"])
        add = nt.nodes.new("ShaderNodeAddShader")
        nt.links.new(diffuse.outputs[0], add.inputs[0])
        nt.links.new(emit.outputs[0], add.inputs[1])
        nt.links.new(add.outputs[0], out.inputs["Surface"])
    else:
        nt.links.new(diffuse.outputs[0], out.inputs["Surface"])
    mesh.materials.append(m)
slot = {n: i for i, n in enumerate(names)}
for poly, (_, name) in zip(mesh.polygons, faces):
    poly.material_index = slot.get(name, 0)
    poly.use_smooth = False
mesh.update()
scene.collection.objects.link(bpy.data.objects.new("cornell", mesh))

world = bpy.data.worlds.new("black")
world.use_nodes = True
world.node_tree.nodes["Background"].inputs["Color"].default_value = (0, 0, 0, 1)
scene.world = world

cam_data = bpy.data.cameras.new("camera")
cam_data.sensor_fit = "VERTICAL"
cam_data.angle_y = math.radians(CAMERA["fov"])  # with a vertical fit: the vertical field of view
cam_data.clip_start, cam_data.clip_end = 0.01, 1000
cam = bpy.data.objects.new("camera", cam_data)
eye = mathutils.Vector(CAMERA["position"])
fwd = (mathutils.Vector(CAMERA["look_at"]) - eye).normalized()
right = fwd.cross(mathutils.Vector(CAMERA["up"])).normalized()
up = right.cross(fwd)
rot = mathutils.Matrix((right, up, -fwd)).transposed()  # columns: camera x, y, z (looks down -z)
cam.matrix_world = mathutils.Matrix.Translation(eye) @ rot.to_4x4()
scene.collection.objects.link(cam)
scene.camera = cam

scene.render.engine = "CYCLES"
c = scene.cycles
c.device = "CPU"
c.samples = spp
c.use_adaptive_sampling = False
c.use_denoising = False
c.max_bounces = c.diffuse_bounces = bounces
c.glossy_bounces = c.transmission_bounces = c.volume_bounces = 0
c.transparent_max_bounces = 0
c.sample_clamp_direct = c.sample_clamp_indirect = 0
c.blur_glossy = 0
c.light_sampling_threshold = 0
c.caustics_reflective = c.caustics_refractive = True
c.pixel_filter_type = "BOX"
c.filter_width = 1.0
c.seed = 0
scene.render.threads_mode = "FIXED"
scene.render.threads = threads
scene.render.resolution_x, scene.render.resolution_y = width, height
scene.render.resolution_percentage = 100
scene.render.use_persistent_data = False
scene.view_settings.view_transform = "Standard"
if out_path.endswith(".png"):  # for looking at: sRGB, clamped, as Candela's default PNG
    scene.render.image_settings.file_format = "PNG"
else:
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_depth = "32"
    scene.render.image_settings.exr_codec = "NONE"
scene.render.filepath = out_path

t0 = time.perf_counter()
bpy.ops.render.render(write_still=True)
print("cycles-render-seconds %.3f" % (time.perf_counter() - t0))
