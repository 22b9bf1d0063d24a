#!/usr/bin/env python3
"""The largest inputs herd accepts on its default options, and the peak memory each command takes.

Issue 20 asks that memory stay under 2 GB for any input that passes the checks. The inputs are
made here from the built-in horse (`herd horse`), each at one of the limits in
anim/include/herd/anim/limits.hpp, systems::max_coat_passes or the parade's option bounds:

  geometry  the horse's primitive repeated until the accessors decode to just under 256 MiB
  image     the horse with an 8192² RGB base coat (192 MiB decoded, with its three masks)
  recipe    32 texture modifiers of 7 procedural masks: 256 passes a coat
  horses    --horses 10000
  frame     --size 8192x8192

Prints one JSON object: per case, the command and the peak resident set in MiB (ru_maxrss of
the child). A benchmark, not a test: it takes minutes and about 2 GB.

  bench/scenes/memory_bounds.py build/bin/herd [WORK_DIR]
"""
import json
import resource
import struct
import subprocess
import sys
import tempfile
from pathlib import Path


def read_glb(path):
    data = path.read_bytes()
    json_length = struct.unpack("<I", data[12:16])[0]
    document = json.loads(data[20:20 + json_length])
    at = 20 + json_length
    bin_length = struct.unpack("<I", data[at:at + 4])[0]
    return document, bytearray(data[at + 8:at + 8 + bin_length])


def write_glb(path, document, binary):
    while len(binary) % 4:
        binary += b"\0"
    document["buffers"][0]["byteLength"] = len(binary)
    text = json.dumps(document).encode()
    text += b" " * ((4 - len(text) % 4) % 4)
    header = struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(text) + 8 + len(binary))
    path.write_bytes(header + struct.pack("<II", len(text), 0x4E4F534A) + text +
                     struct.pack("<II", len(binary), 0x004E4942) + bytes(binary))


def geometry_model(horse, out):
    """141 copies of the horse's primitive over a buffer padded to 28 MiB: the most that decode within 256 MiB."""
    document, binary = read_glb(horse)
    primitive = document["meshes"][0]["primitives"][0]
    document["meshes"][0]["primitives"] = [primitive] * 141
    binary += b"\0" * (28 << 20)
    write_glb(out, document, binary)


def image_model(horse, out, work):
    """The horse with its base coat replaced by an 8192² RGB PNG (a smooth gradient)."""
    png = work / "coat_8192.png"
    subprocess.run(["oiiotool", "--pattern",
                    "fill:topleft=0.6,0.4,0.2:topright=0.3,0.2,0.1:bottomleft=0.8,0.7,0.5:bottomright=0.1,0.1,0.1",
                    "8192x8192", "3", "-d", "uint8", "-o", str(png)], check=True)
    document, binary = read_glb(horse)
    while len(binary) % 4:
        binary += b"\0"
    encoded = png.read_bytes()
    document["bufferViews"].append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(encoded)})
    binary += encoded
    material = document["materials"][document["meshes"][0]["primitives"][0]["material"]]
    texture = document["textures"][material["pbrMetallicRoughness"]["baseColorTexture"]["index"]]
    document["images"][texture["source"]] = {"name": "coat_8192", "mimeType": "image/png",
                                             "bufferView": len(document["bufferViews"]) - 1}
    write_glb(out, document, binary)


def heavy_recipe(out):
    modifiers = [{"name": f"m{m}", "lightness": 0.1, "saturation": -0.1,
                  "procedural": [{"frequency": [3 + k, 2 + k, 4 + k], "threshold": 0.3} for k in range(7)]}
                 for m in range(32)]
    out.write_text(json.dumps({"name": "heaviest", "subsystems": [{"name": "heavy", "texture_modifiers": modifiers}]}))


def peak_mb(command):
    """Runs `command` as this process's only child; its peak resident set in MiB."""
    result = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if result.returncode != 0:
        raise SystemExit(f"memory_bounds: {' '.join(command)} failed: {result.stderr.strip()}")
    return resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0  # KiB on Linux


def main():
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    herd = str(Path(sys.argv[1]).resolve())
    work = Path(sys.argv[2]) if len(sys.argv) > 2 else Path(tempfile.mkdtemp(prefix="herd_memory_"))
    work.mkdir(parents=True, exist_ok=True)
    horse = work / "horse.glb"
    subprocess.run([herd, "horse", "--out", str(horse)], check=True, stdout=subprocess.DEVNULL)
    geometry_model(horse, work / "geometry.glb")
    image_model(horse, work / "image.glb", work)
    heavy_recipe(work / "heaviest.json")
    cases = {
        "geometry_vary": [herd, "vary", "--count", "1", "--model", str(work / "geometry.glb"), "--out", str(work / "g_vary")],
        "geometry_parade": [herd, "parade", "--headless", "--frames", "1", "--model", str(work / "geometry.glb")],
        "geometry_info": [herd, "info", str(work / "geometry.glb")],
        "image_vary": [herd, "vary", "--count", "1", "--model", str(work / "image.glb"), "--out", str(work / "i_vary")],
        "image_parade": [herd, "parade", "--headless", "--frames", "1", "--model", str(work / "image.glb")],
        "recipe_vary": [herd, "vary", "--count", "2", "--recipe", str(work / "heaviest.json"), "--out", str(work / "r_vary")],
        "horses_parade": [herd, "parade", "--headless", "--frames", "1", "--horses", "10000"],
        "frame_parade": [herd, "parade", "--headless", "--frames", "1", "--size", "8192x8192"],
    }
    report = {}
    for name in cases:
        # Each case from a fresh interpreter: RUSAGE_CHILDREN keeps the largest child's peak.
        probe = subprocess.run([sys.executable, __file__, "--peak", *cases[name]], capture_output=True, text=True)
        if probe.returncode != 0:
            raise SystemExit(probe.stderr.strip())
        report[name] = {"command": " ".join(cases[name][1:]), "peak_rss_mib": round(float(probe.stdout), 1)}
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--peak":
        print(peak_mb(sys.argv[2:]))
    else:
        main()
