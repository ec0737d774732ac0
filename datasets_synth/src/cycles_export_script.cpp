#include "cycles_export_script.h"

namespace etalon::cycles {

const char* CyclesRuntimeScript() {
  return R"PY(
import math
import os
import sys
import traceback

import bpy
from mathutils import Matrix, Vector


class ExportError(Exception):
    pass


def new_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.render.threads_mode = "FIXED"
    scene.render.threads = SCENE["threads"]
    # Linear output: the EXR files are scene-referred, no view transform.
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    scene.render.film_transparent = False
    scene.view_layers[0].use_pass_object_index = True
    return scene


def link(scene, ob):
    scene.collection.objects.link(ob)
    return ob


def mesh_object(scene, name, leaf):
    xyz = leaf["vertices"]
    me = bpy.data.meshes.new(name)
    me.from_pydata([tuple(xyz[i:i + 3]) for i in range(0, len(xyz), 3)], [], leaf["faces"])
    if me.validate():
        raise ExportError("the mesh of {} was invalid".format(name))
    me.update()
    return link(scene, bpy.data.objects.new(name, me))


def remove(ob):
    me = ob.data
    bpy.data.objects.remove(ob)
    bpy.data.meshes.remove(me)


def apply_boolean(base, other, operation):
    # The operation applied to base's mesh: evaluated through the dependency graph, then baked.
    m = base.modifiers.new("csg", "BOOLEAN")
    m.operation = operation
    m.solver = "EXACT"
    m.material_mode = "TRANSFER"
    m.object = other
    depsgraph = bpy.context.evaluated_depsgraph_get()
    baked = bpy.data.meshes.new_from_object(base.evaluated_get(depsgraph))
    old = base.data
    base.modifiers.clear()
    base.data = baked
    bpy.data.meshes.remove(old)
    remove(other)


def build(scene, node, name, materials):
    if "vertices" in node:
        ob = mesh_object(scene, name, node)
        ob.data.materials.append(materials[node["material"]])
        return ob
    parts = [build(scene, c, "{}.{}".format(name, i), materials) for i, c in enumerate(node["children"])]
    for other in parts[1:]:
        apply_boolean(parts[0], other, node["op"])
    return parts[0]


def material(spec):
    mat = bpy.data.materials.new(spec["name"])
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    if spec["kind"] == "diffuse":
        bsdf = nodes.new("ShaderNodeBsdfDiffuse")
        bsdf.inputs["Color"].default_value = spec["base"] + [1.0]
        bsdf.inputs["Roughness"].default_value = 0.0  # Lambert
    else:
        bsdf = nodes.new("ShaderNodeBsdfPrincipled")
        bsdf.inputs["Base Color"].default_value = spec["base"] + [1.0]
        bsdf.inputs["Roughness"].default_value = spec["roughness"]
        bsdf.inputs["Specular"].default_value = spec["specular"]
        bsdf.inputs["Metallic"].default_value = 0.0
    mat.node_tree.links.new(bsdf.outputs["BSDF"], out.inputs["Surface"])
    return mat


def build_geometry(scene):
    ground = SCENE["ground"]
    if ground:
        s, h = ground["half_size"], ground["height"]
        ob = mesh_object(scene, "ground", {"vertices": [-s, -s, h, s, -s, h, s, s, h, -s, s, h],
                                           "faces": [[0, 1, 2, 3]]})
        ob.data.materials.append(material(ground["material"]))
        ob.pass_index = 1
    materials = [material(m) for m in SCENE["materials"]]
    for o in SCENE["objects"]:
        ob = build(scene, o["csg"], o["name"], materials)
        if len(ob.data.polygons) == 0:
            raise ExportError("the solid of {} came out of the Boolean operations empty".format(o["name"]))
        ob.pass_index = o["pass_index"]
        # Curved surfaces smooth, edges sharp: the meshes' curved faces meet at < 10 degrees, solid edges at more.
        for poly in ob.data.polygons:
            poly.use_smooth = True
        ob.data.use_auto_smooth = True
        ob.data.auto_smooth_angle = math.radians(30.0)


def set_world(scene, sun_disc):
    world = bpy.data.worlds.new("sky")
    world.use_nodes = True
    nodes = world.node_tree.nodes
    nodes.clear()
    out = nodes.new("ShaderNodeOutputWorld")
    bg = nodes.new("ShaderNodeBackground")
    bg.inputs["Strength"].default_value = 1.0
    sky = SCENE["sky"]
    if sky is None:
        bg.inputs["Color"].default_value = (0.0, 0.0, 0.0, 1.0)
    else:
        tex = nodes.new("ShaderNodeTexSky")
        tex.sky_type = "NISHITA"
        for key in ("sun_elevation", "sun_rotation", "sun_size", "altitude", "air_density", "dust_density",
                    "ozone_density"):
            setattr(tex, key, sky[key])
        tex.sun_disc = sun_disc
        tex.sun_intensity = 1.0
        world.node_tree.links.new(tex.outputs["Color"], bg.inputs["Color"])
    world.node_tree.links.new(bg.outputs["Background"], out.inputs["Surface"])
    scene.world = world


def camera_object(scene, name, lens_mm):
    cam = bpy.data.cameras.new(name)
    cam.type = "PERSP"
    cam.sensor_fit = "HORIZONTAL"
    cam.sensor_width = SCENE["camera"]["sensor_mm"]
    cam.lens = lens_mm
    cam.clip_start = SCENE["clip_start"]
    cam.clip_end = SCENE["clip_end"]
    return link(scene, bpy.data.objects.new(name, cam))


def place_camera(ob, spec):
    # Blender's camera looks down its -Z with +Y up and +X right.
    r, u, f, p = spec["right"], spec["up"], spec["forward"], spec["position"]
    ob.matrix_world = Matrix(((r[0], u[0], -f[0], p[0]), (r[1], u[1], -f[1], p[1]), (r[2], u[2], -f[2], p[2]),
                              (0.0, 0.0, 0.0, 1.0)))


def render_settings(scene, width, height, samples, filter_width):
    scene.render.resolution_x = width
    scene.render.resolution_y = height
    scene.render.resolution_percentage = 100
    scene.render.pixel_aspect_x = 1.0
    scene.render.pixel_aspect_y = 1.0
    c = scene.cycles
    c.samples = samples
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.seed = SCENE["seed"]
    # A box filter one pixel wide: each pixel integrates the radiance over its own square, like etalon's n×n.
    c.pixel_filter_type = "BOX"
    c.filter_width = filter_width
    b = SCENE["bounces"]
    c.max_bounces = b
    c.diffuse_bounces = b
    c.glossy_bounces = b
    c.transmission_bounces = 0
    c.transparent_max_bounces = 0
    c.volume_bounces = 0
    c.caustics_reflective = False
    c.caustics_refractive = False


def read_exr(path):
    img = bpy.data.images.load(path)
    w, h = img.size
    px = list(img.pixels)
    bpy.data.images.remove(img)
    return w, h, px


def meter_sun(scene):
    # The sun lamp's irradiance, measured from Nishita's own sun disc: a telephoto camera pointing at the sun
    # sees the disc (limb darkening and atmospheric extinction included) on the sky; the disc's radiance
    # above the sky around it, summed over the pixels' solid angles, is the direct irradiance.
    sky = SCENE["sky"]
    set_world(scene, True)
    meshes = [ob for ob in scene.objects if ob.type == "MESH"]
    for ob in meshes:
        ob.hide_render = True
    n, fov = 48, 3.0 * sky["sun_size"]
    meter = camera_object(scene, "meter", 0.5 * SCENE["camera"]["sensor_mm"] / math.tan(0.5 * fov))
    d = Vector(SCENE["sky"]["dir_to_sun"])
    meter.rotation_mode = "QUATERNION"
    meter.rotation_quaternion = d.to_track_quat("-Z", "Y" if abs(d.z) > 0.9 else "Z")
    scene.camera = meter
    render_settings(scene, n, n, 16, 1.0)
    scene.use_nodes = False
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_mode = "RGB"
    scene.render.image_settings.color_depth = "32"
    scene.render.filepath = os.path.join(SCENE["work_dir"], "sun_meter.exr")
    bpy.ops.render.render(write_still=True)
    w, h, px = read_exr(scene.render.filepath)
    border = [i for i in range(w * h) if min(i % w, i // w, w - 1 - i % w, h - 1 - i // w) == 0]
    sky_rgb = [sorted(px[4 * i + c] for i in border)[len(border) // 2] for c in range(3)]
    pixel_sr = (fov / n) ** 2
    irradiance = [0.0, 0.0, 0.0]
    cx = cy = total = 0.0
    for i in range(w * h):
        excess = [px[4 * i + c] - sky_rgb[c] for c in range(3)]
        for c in range(3):
            irradiance[c] += excess[c] * pixel_sr
        y = 0.2126 * excess[0] + 0.7152 * excess[1] + 0.0722 * excess[2]
        if y > 0:
            cx, cy, total = cx + y * (i % w), cy + y * (i // w), total + y
    if total <= 0 or min(irradiance) <= 0:
        raise ExportError("the Nishita sun disc is not in the sun's direction")
    off = math.hypot(cx / total - 0.5 * (w - 1), cy / total - 0.5 * (h - 1)) * fov / n
    if off > 0.25 * sky["sun_size"]:
        raise ExportError("the Nishita sun disc is {:.3f} deg off the sun's direction".format(math.degrees(off)))
    for ob in meshes:
        ob.hide_render = False
    bpy.data.objects.remove(meter)
    return irradiance


def add_sun_lamp(scene, irradiance):
    strength = max(irradiance)
    lamp = bpy.data.lights.new("sun", "SUN")
    lamp.energy = strength  # W/m² in Blender's terms: the irradiance on a surface facing the sun
    lamp.color = [c / strength for c in irradiance]
    lamp.angle = SCENE["sky"]["sun_size"]
    ob = link(scene, bpy.data.objects.new("sun", lamp))
    ob.rotation_mode = "QUATERNION"
    ob.rotation_quaternion = Vector(SCENE["sky"]["dir_to_sun"]).to_track_quat("Z", "Y")
    print("etalon-cycles: sun irradiance {:.6g} {:.6g} {:.6g}".format(*irradiance), flush=True)


def file_outputs(scene):
    scene.use_nodes = True
    tree = scene.node_tree
    tree.nodes.clear()
    layer = tree.nodes.new("CompositorNodeRLayers")
    out = tree.nodes.new("CompositorNodeOutputFile")
    out.base_path = SCENE["work_dir"]
    out.format.file_format = "OPEN_EXR"
    out.format.color_mode = "RGB"
    out.format.color_depth = "32"
    out.format.exr_codec = "ZIP"
    out.file_slots.clear()
    out.file_slots.new("photo_")
    out.file_slots.new("index_")
    tree.links.new(layer.outputs["Image"], out.inputs["photo_"])
    tree.links.new(layer.outputs["IndexOB"], out.inputs["index_"])


def run():
    scene = new_scene()
    build_geometry(scene)
    photo = SCENE["mode"] == "photo"
    if photo:
        add_sun_lamp(scene, meter_sun(scene))
    set_world(scene, False)
    cam = camera_object(scene, "camera", SCENE["camera"]["lens_mm"])
    place_camera(cam, SCENE["camera"])
    scene.camera = cam
    # The id mode samples each pixel at its centre, as etalon's id image does.
    render_settings(scene, SCENE["width"], SCENE["height"], SCENE["samples"], 1.0 if photo else 0.01)
    file_outputs(scene)
    bpy.ops.render.render(write_still=False)
    for slot, target in (("photo_", SCENE["photo_file"]), ("index_", SCENE["index_file"])):
        os.replace(os.path.join(SCENE["work_dir"], "{}{:04d}.exr".format(slot, scene.frame_current)), target)
    print("etalon-cycles: done", flush=True)


def main():
    try:
        run()
    except Exception as e:
        traceback.print_exc()
        print("etalon-cycles: error: {}".format(e), flush=True)
        sys.exit(3)
)PY";
}

}  // namespace etalon::cycles
