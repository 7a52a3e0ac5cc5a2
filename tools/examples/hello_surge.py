#!/usr/bin/env python3
"""Surge from Python through the C API, with the standard library's ctypes only.

A tank, a block of water and a dropped box, as hello_surge.c; prints the box height each
second, then reads the particle positions as a memoryview over Surge's own arrays (no copy).

The library is the one named by the SURGE_LIBRARY environment variable, else the system's
library search finds libsurge (or libsurge_c). The structures below mirror surge/surge.h of
the version in HEADER_VERSION; world creation refuses a library of another version.
"""
import ctypes
import ctypes.util
import os
import sys

HEADER_VERSION = 4000  # SURGE_VERSION of the surge.h these structures mirror: 0.4.0.


def load_library():
    path = os.environ.get("SURGE_LIBRARY")
    if not path:
        path = ctypes.util.find_library("surge") or ctypes.util.find_library("surge_c")
    if not path:
        sys.exit("hello_surge.py: Surge not found: install it, or set SURGE_LIBRARY to libsurge_c.so")
    return ctypes.CDLL(path)


# ---- surge.h, the parts this example uses ------------------------------------------------
c_float, c_bool, c_int, c_int32, c_uint32, c_uint16, c_int16, c_uint8 = (
    ctypes.c_float, ctypes.c_bool, ctypes.c_int, ctypes.c_int32, ctypes.c_uint32, ctypes.c_uint16,
    ctypes.c_int16, ctypes.c_uint8)
c_uintptr = ctypes.c_size_t  # uintptr_t on the platforms Surge builds for.


class Vec2(ctypes.Structure):
    _fields_ = [("x", c_float), ("y", c_float)]


class Color(ctypes.Structure):
    _fields_ = [("r", c_uint8), ("g", c_uint8), ("b", c_uint8), ("a", c_uint8)]


class Transform(ctypes.Structure):
    _fields_ = [("position", Vec2), ("angle", c_float)]


class Id(ctypes.Structure):
    """surge_world_id, surge_body_id, surge_group_id, ...: a slot and a generation."""
    _fields_ = [("slot", c_uint32), ("generation", c_uint32)]


class ParticleSystemDef(ctypes.Structure):
    _fields_ = [("radius", c_float), ("density", c_float), ("gravity_scale", c_float), ("max_count", c_uint32),
                ("destroy_by_age", c_bool), ("lifetime_granularity", c_float)] + [
                    (name + "_strength", c_float)
                    for name in ("pressure", "damping", "elastic", "spring", "viscous", "surface_tension_pressure",
                                 "surface_tension_normal", "repulsive", "powder", "ejection", "static_pressure")
                ] + [("static_pressure_relaxation", c_float), ("static_pressure_iterations", c_int32),
                     ("color_mixing_strength", c_float), ("body_contact_offset", c_float),
                     ("enable_sleep", c_bool), ("linear_sleep_tolerance", c_float), ("max_sleep_speed", c_float),
                     ("angular_sleep_tolerance", c_float), ("time_to_sleep", c_float)]


class Filter(ctypes.Structure):
    _fields_ = [("category_bits", c_uint16), ("mask_bits", c_uint16), ("group_index", c_int16)]


class WorldDef(ctypes.Structure):
    _fields_ = [("gravity", Vec2), ("velocity_iterations", c_int32), ("position_iterations", c_int32),
                ("particle_iterations", c_int32), ("thread_count", c_int32), ("allow_sleeping", c_bool),
                ("continuous_physics", c_bool), ("particle_system", ParticleSystemDef), ("particle_filter", Filter),
                ("strict_contact_check", c_bool), ("fixture_filter", ctypes.c_void_p),
                ("fixture_filter_context", ctypes.c_void_p), ("internal_value", c_int32)]


class BodyDef(ctypes.Structure):
    _fields_ = [("type", c_int), ("position", Vec2), ("angle", c_float), ("linear_velocity", Vec2),
                ("angular_velocity", c_float), ("linear_damping", c_float), ("angular_damping", c_float),
                ("gravity_scale", c_float), ("allow_sleep", c_bool), ("awake", c_bool), ("fixed_rotation", c_bool),
                ("bullet", c_bool), ("user_data", c_uintptr), ("internal_value", c_int32)]


class FixtureDef(ctypes.Structure):
    _fields_ = [("density", c_float), ("friction", c_float), ("restitution", c_float),
                ("restitution_threshold", c_float), ("is_sensor", c_bool), ("filter", Filter),
                ("user_data", c_uintptr), ("internal_value", c_int32)]


class Shape(ctypes.Structure):
    _fields_ = [("type", c_int), ("center", Vec2), ("radius", c_float), ("half_width", c_float),
                ("half_height", c_float), ("angle", c_float), ("vertices", ctypes.POINTER(Vec2)),
                ("vertex_count", c_uint32), ("loop", c_bool)]


class GroupDef(ctypes.Structure):
    _fields_ = [("flags", c_uint32), ("group_flags", c_uint32), ("position", Vec2), ("angle", c_float),
                ("linear_velocity", Vec2), ("angular_velocity", c_float), ("color", Color), ("strength", c_float),
                ("stride", c_float), ("lifetime", c_float), ("user_data", c_uintptr),
                ("shape", ctypes.POINTER(Shape)), ("positions", ctypes.POINTER(Vec2)), ("position_count", c_uint32),
                ("internal_value", c_int32)]


class FloatArray(ctypes.Structure):
    _fields_ = [("data", ctypes.c_void_p), ("count", c_uint32)]


SURGE_OK = 0
SURGE_SHAPE_BOX, SURGE_SHAPE_CHAIN = 2, 5
SURGE_BODY_DYNAMIC = 2


def declare(lib):
    ref = ctypes.POINTER
    signatures = {
        "surge_last_error": (ctypes.c_char_p, []),
        "surge_status_name": (ctypes.c_char_p, [c_int]),
        "surge_default_world_def": (WorldDef, []),
        "surge_world_create_with_version": (c_int, [ref(WorldDef), c_int32, ref(Id)]),
        "surge_world_destroy": (c_int, [Id]),
        "surge_world_step": (c_int, [Id, c_float]),
        "surge_world_get_particle_count": (c_int, [Id, ref(c_uint32)]),
        "surge_default_body_def": (BodyDef, []),
        "surge_body_create": (c_int, [Id, ref(BodyDef), ref(Id)]),
        "surge_body_get_transform": (c_int, [Id, Id, ref(Transform)]),
        "surge_default_fixture_def": (FixtureDef, []),
        "surge_fixture_create": (c_int, [Id, Id, ref(FixtureDef), ref(Shape), ref(Id)]),
        "surge_default_group_def": (GroupDef, []),
        "surge_group_create": (c_int, [Id, ref(GroupDef), ref(Id)]),
        "surge_particles_get_positions": (c_int, [Id, ref(FloatArray), ref(FloatArray)]),
    }
    for name, (restype, argtypes) in signatures.items():
        function = getattr(lib, name)
        function.restype, function.argtypes = restype, argtypes


def main():
    lib = load_library()
    declare(lib)

    def check(status):
        if status != SURGE_OK:
            sys.exit("hello_surge.py: %s: %s" % (lib.surge_status_name(status).decode(),
                                                   lib.surge_last_error().decode()))

    world_def = lib.surge_default_world_def()
    world_def.particle_system.radius = 0.04
    world_def.particle_iterations = 3
    world = Id()
    check(lib.surge_world_create_with_version(ctypes.byref(world_def), HEADER_VERSION, ctypes.byref(world)))

    # The tank: right wall, floor, left wall (Box2D chains hold bodies on their right side).
    outline = (Vec2 * 4)(Vec2(1.0, 1.5), Vec2(1.0, 0.0), Vec2(-1.0, 0.0), Vec2(-1.0, 1.5))
    tank_def, tank = lib.surge_default_body_def(), Id()
    check(lib.surge_body_create(world, ctypes.byref(tank_def), ctypes.byref(tank)))
    fixture_def = lib.surge_default_fixture_def()
    chain = Shape(type=SURGE_SHAPE_CHAIN, vertices=outline, vertex_count=4)
    check(lib.surge_fixture_create(world, tank, ctypes.byref(fixture_def), ctypes.byref(chain), None))

    # A block of water, 1.6 m x 0.6 m, on the floor.
    block = Shape(type=SURGE_SHAPE_BOX, half_width=0.8, half_height=0.3, center=Vec2(0.0, 0.35))
    water_def, water = lib.surge_default_group_def(), Id()
    water_def.shape = ctypes.pointer(block)
    check(lib.surge_group_create(world, ctypes.byref(water_def), ctypes.byref(water)))

    # The box: 0.4 m x 0.3 m, half as dense as the water, dropped from 2.5 m.
    box_def, box = lib.surge_default_body_def(), Id()
    box_def.type = SURGE_BODY_DYNAMIC
    box_def.position = Vec2(0.2, 2.5)
    check(lib.surge_body_create(world, ctypes.byref(box_def), ctypes.byref(box)))
    fixture_def.density = 0.5
    square = Shape(type=SURGE_SHAPE_BOX, half_width=0.2, half_height=0.15)
    check(lib.surge_fixture_create(world, box, ctypes.byref(fixture_def), ctypes.byref(square), None))

    where = Transform()
    for step in range(1, 3 * 60 + 1):
        check(lib.surge_world_step(world, 1.0 / 60.0))
        if step % 60 == 0:
            check(lib.surge_body_get_transform(world, box, ctypes.byref(where)))
            print("t = %d s: box height %.3f m" % (step // 60, where.position.y))

    # Zero copy: a memoryview over the world's own y array. It is valid until the next call
    # that changes the particles (a step, a creation, a destruction ...).
    x, y = FloatArray(), FloatArray()
    check(lib.surge_particles_get_positions(world, ctypes.byref(x), ctypes.byref(y)))
    heights = memoryview((c_float * y.count).from_address(y.data)).cast("B").cast("f")
    count = ctypes.c_uint32()
    check(lib.surge_world_get_particle_count(world, ctypes.byref(count)))
    mean = sum(heights) / len(heights)
    print("%d particles; their heights as a memoryview (format %r, %d bytes, no copy): mean %.3f m, top %.3f m"
          % (len(heights), heights.format, heights.nbytes, mean, max(heights)))

    ok = len(heights) == count.value > 0 and 0.0 < mean < 0.7 and 0.0 < where.position.y < 2.5
    check(lib.surge_world_destroy(world))
    if not ok:
        sys.exit("hello_surge.py: unexpected result (water or box outside the tank)")


if __name__ == "__main__":
    main()
