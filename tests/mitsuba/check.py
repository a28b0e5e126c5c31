#!/usr/bin/env python3
"""skylum's environment maps rendered by Mitsuba 3 (issue 23).

A large white Lambertian plane (reflectance 1) lit by skylum's sky is seen by a radiancemeter
pointing down at it; Mitsuba's `direct` integrator samples the emitters (a 7e-5 sr sun is found by
the envmap's own importance sampling, or is a `directional` emitter). The plane's radiance is
E / pi, so the illuminance on it is pi x Y x 683 lm/W, Y the CIE Y of the rendered linear sRGB
(the map's units: W m^-2 sr^-1 weighted by the CIE functions, skylum envmap --units radiance).

Checked, for physical:aod=0.1 at sun zenith 30 and 60 deg:
  1. the orientation: Mitsuba's envmap reads skylum's equirect map with the sun where the sidecar
     (FILE.sun.json, key direction_to_sun.mitsuba) says, and not at its mirror image;
  2. the equirect map with its sun disc against `skylum sunlight`'s global horizontal
     illuminance (1 %);
  3. the map without the sun plus the sidecar's `directional` emitter (its dict; its XML loads to
     the same emitter) against the same (1 %), and against scene 2 (1 %);
  4. the map without the sun alone against the diffuse horizontal illuminance (1 %);
  5. the equal-area map (pbrt-v4's layout; Mitsuba's envmap reads lat-long maps only) through
     its own integral, sum Y cos(Z) 4 pi / N^2 with the directions of pbrt-v4's
     EqualAreaSquareToSphere written here afresh, against the global horizontal illuminance (1 %).

Usage: check.py SKYLUM_BINARY WORKDIR
"""
import json
import math
import os
import subprocess
import sys
import time

import mitsuba as mi
import numpy as np

mi.set_variant("scalar_rgb")

SKYLUM, WORK = sys.argv[1], sys.argv[2]
os.makedirs(WORK, exist_ok=True)
MODEL = "physical:aod=0.1"
AZIMUTH = 135.0  # south-east: neither axis, so a swapped or mirrored frame shows
# CIE Y of linear sRGB: the middle row of the sRGB-to-XYZ matrix (IEC 61966-2-1, D65).
Y_OF_SRGB = np.array([0.2126729, 0.7151522, 0.0721750])
K_M = 683.0  # lm/W, skylum's units (XYZ / 683)
SAMPLES = 1 << 17
failures = []


def skylum(*args):
    out = subprocess.run([SKYLUM, *args], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"skylum {' '.join(args)}: {out.stderr}")
    return out.stdout


def check(what, got, want, tol=0.01):
    rel = got / want - 1.0
    ok = abs(rel) <= tol
    print(f"  {what}: {got:.1f} against {want:.1f} lx ({100 * rel:+.3f} %) {'ok' if ok else 'FAILED'}")
    if not ok:
        failures.append(what)


def plane_illuminance(emitters):
    """pi x Y x 683 of the radiance a white Lambertian plane (normal +y) reflects."""
    scene = {
        "type": "scene",
        "integrator": {"type": "direct", "emitter_samples": 1, "bsdf_samples": 0},
        "plane": {
            "type": "rectangle",
            "to_world": mi.ScalarTransform4f().rotate([1, 0, 0], -90).scale(1000),
            "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [1, 1, 1]}},
        },
        "meter": {
            "type": "radiancemeter",
            "origin": [0, 1, 0],
            "direction": [0, -1, 0],
            "film": {"type": "hdrfilm", "width": 1, "height": 1, "rfilter": {"type": "box"},
                     "pixel_format": "rgb"},
            "sampler": {"type": "independent", "sample_count": SAMPLES},
        },
    }
    scene.update(emitters)
    img = np.array(mi.render(mi.load_dict(scene))).reshape(-1)[:3]
    return math.pi * float(Y_OF_SRGB @ img) * K_M


def radiance_seen(envmap_path, direction):
    """Y x 683 of the envmap alone seen along `direction` (a radiancemeter at the origin)."""
    scene = {
        "type": "scene",
        "integrator": {"type": "direct"},
        "sky": {"type": "envmap", "filename": envmap_path},
        "meter": {
            "type": "radiancemeter",
            "origin": [0, 0, 0],
            "direction": list(direction),
            "film": {"type": "hdrfilm", "width": 1, "height": 1, "rfilter": {"type": "box"},
                     "pixel_format": "rgb"},
            "sampler": {"type": "independent", "sample_count": 4},
        },
    }
    img = np.array(mi.render(mi.load_dict(scene))).reshape(-1)[:3]
    return float(Y_OF_SRGB @ img) * K_M


def equal_area_to_direction(u, v):
    """pbrt-v4 EqualAreaSquareToSphere (Clarberg 2008), vectorised: z up."""
    up, vp = 2 * u - 1, 2 * v - 1
    au, av = np.abs(up), np.abs(vp)
    signed = 1 - (au + av)
    r = 1 - np.abs(signed)
    phi = np.where(r == 0, 1, (av - au) / np.where(r == 0, 1, r) + 1) * np.pi / 4
    z = np.copysign(1 - r * r, signed)
    s = r * np.sqrt(np.maximum(2 - r * r, 0))
    return np.copysign(np.cos(phi), up) * s, np.copysign(np.sin(phi), vp) * s, z


def equal_area_illuminance(path):
    img = np.array(mi.Bitmap(path).convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.Float32,
                                           srgb_gamma=False))
    n = img.shape[0]
    assert img.shape[1] == n, img.shape
    c = (np.arange(n) + 0.5) / n
    u, v = np.meshgrid(c, c)  # u along a row (x), v down the rows (y)
    _, _, z = equal_area_to_direction(u, v)
    y = img[:, :, :3] @ Y_OF_SRGB
    return float(np.sum(np.where(z > 0, y * z, 0.0)) * 4 * np.pi / (n * n)) * K_M


start = time.time()
for zenith in (30.0, 60.0):
    print(f"{MODEL}, sun zenith {zenith} deg, azimuth {AZIMUTH} deg")
    sun = ["--sun-zenith", str(zenith), "--sun-azimuth", str(AZIMUTH)]
    light = json.loads(skylum("sunlight", "--model", MODEL, *sun, "--format", "json"))
    ghi = light["global_horizontal"]["illuminance"]
    dhi = light["diffuse_horizontal"]["illuminance"]
    disc_map = os.path.join(WORK, f"disc-{zenith:g}.exr")
    bare_map = os.path.join(WORK, f"bare-{zenith:g}.exr")
    ea_map = os.path.join(WORK, f"ea-{zenith:g}.exr")
    common = ["envmap", "--model", MODEL, *sun]
    skylum(*common, "--sun", "--size", "1024x512", "-o", disc_map)
    skylum(*common, "--sun", "light", "--size", "1024x512", "-o", bare_map)
    skylum(*common, "--sun", "--layout", "equal-area", "--size", "512x512", "-o", ea_map)
    sidecar = json.load(open(os.path.join(WORK, f"bare-{zenith:g}.sun.json")))

    # 1. Orientation, by experiment: the sun is where the sidecar says in Mitsuba's frame, and
    # not at its mirror images (east and west swapped; north and south swapped).
    d = np.array(sidecar["direction_to_sun"]["mitsuba"])
    at_sun = radiance_seen(disc_map, d)
    mirrors = [radiance_seen(disc_map, d * np.array(m)) for m in ([-1, 1, 1], [1, 1, -1])]
    ok = at_sun > 1e3 * max(mirrors) and at_sun > 1e7
    print(f"  orientation: {at_sun:.3e} cd/m^2 towards the sidecar's sun, {max(mirrors):.3e} at "
          f"its mirror images {'ok' if ok else 'FAILED'}")
    if not ok:
        failures.append("orientation")

    # 2. The map with the sun disc.
    e_disc = plane_illuminance({"sky": {"type": "envmap", "filename": disc_map}})
    check("envmap with the sun disc vs skylum sunlight global horizontal", e_disc, ghi)

    # 3. The map without the sun and the directional sun, from the dict; the XML is the same.
    emitter = sidecar["mitsuba"]["dict"]
    from_xml = mi.load_string(f'<scene version="3.0.0">{sidecar["mitsuba"]["xml"]}</scene>')
    xml_params = mi.traverse(from_xml.emitters()[0])
    dict_params = mi.traverse(mi.load_dict(emitter))
    def value(v):
        return np.array(v.matrix if hasattr(v, "matrix") else v, dtype=float)

    same = sorted(xml_params.keys()) == sorted(dict_params.keys()) and all(
        np.allclose(value(xml_params[k]), value(dict_params[k]), rtol=1e-6, atol=1e-9)
        for k in dict_params.keys()
    )
    print(f"  the sidecar's XML and dict load to the same emitter: {'ok' if same else 'FAILED'}")
    if not same:
        failures.append("xml vs dict")
    e_light = plane_illuminance(
        {"sky": {"type": "envmap", "filename": bare_map}, "sun": emitter}
    )
    check("envmap without the sun + directional vs skylum sunlight global horizontal", e_light, ghi)
    check("envmap without the sun + directional vs the envmap with the disc", e_light, e_disc)

    # 4. The sky alone.
    e_sky = plane_illuminance({"sky": {"type": "envmap", "filename": bare_map}})
    check("envmap without the sun vs skylum sunlight diffuse horizontal", e_sky, dhi)

    # 5. The equal-area map, through its own integral.
    check("equal-area map's integral vs skylum sunlight global horizontal",
          equal_area_illuminance(ea_map), ghi)

print(f"Mitsuba {mi.__version__} ({mi.variant()}): {time.time() - start:.1f} s")
if failures:
    sys.exit(f"FAILED: {', '.join(failures)}")
