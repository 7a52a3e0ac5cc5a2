"""Runs `surge run --dump` on a bundled scene and reads the frames without Surge: each
.npy with numpy.load, each .vtk with numpy.frombuffer over its big-endian blocks, and checks
that both hold the same particles and that the frames are the steps asked for.
Usage: check_dump.py SURGE_EXECUTABLE SCENE DIR"""
import json
import pathlib
import shutil
import subprocess
import sys

import numpy as np

surge, scene, out = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3])
shutil.rmtree(out, ignore_errors=True)
out.mkdir(parents=True)
summary = json.loads(subprocess.run([surge, "run", scene, "--steps", "6", "--every", "3", "--dump", str(out)],
                                    check=True, capture_output=True, text=True).stdout)
n = summary["particles"]
assert sorted(p.name for p in out.glob("*.vtk")) == ["step_000003.vtk", "step_000006.vtk"], list(out.iterdir())


def read_vtk(path):
    data = path.read_bytes()
    at = 0
    fields = {}

    def line():
        nonlocal at
        end = data.index(b"\n", at)
        text = data[at:end].decode()
        at = end + 1
        return text

    def block(dtype, count):
        nonlocal at
        values = np.frombuffer(data, dtype=dtype, count=count, offset=at)
        at += 4 * count + 1
        return values

    assert line() == "# vtk DataFile Version 3.0"
    line()
    assert line() == "BINARY" and line() == "DATASET POLYDATA"
    count = int(line().split()[1])
    fields["points"] = block(">f4", 3 * count).reshape(count, 3)
    line()
    block(">i4", 2 * count)
    line()
    line()
    fields["velocity"] = block(">f4", 3 * count).reshape(count, 3)
    for name, dtype in (("weight", ">f4"), ("flags", ">u4"), ("group", ">i4")):
        assert line().split()[1] == name
        line()
        fields[name] = block(dtype, count)
    assert at == len(data)
    return fields


for step in (3, 6):
    prefix = out / f"step_{step:06d}"
    position = np.load(f"{prefix}_position.npy")
    velocity = np.load(f"{prefix}_velocity.npy")
    flags = np.load(f"{prefix}_flags.npy")
    weight = np.load(f"{prefix}_weight.npy")
    group = np.load(f"{prefix}_group.npy")
    assert position.shape == (n, 2) and position.dtype == np.float32, (position.shape, position.dtype)
    assert velocity.shape == (n, 2) and flags.dtype == np.uint32 and group.dtype == np.int32
    assert np.isfinite(position).all() and np.isfinite(velocity).all()
    assert (weight > 0).any(), "weights of a stepped scene are not all zero"
    vtk = read_vtk(pathlib.Path(f"{prefix}.vtk"))
    assert np.array_equal(vtk["points"][:, :2], position) and not vtk["points"][:, 2].any()
    assert np.array_equal(vtk["velocity"][:, :2], velocity)
    assert np.array_equal(vtk["weight"], weight) and np.array_equal(vtk["flags"], flags)
    assert np.array_equal(vtk["group"], group)
print(f"ok: {n} particles, 2 frames")
