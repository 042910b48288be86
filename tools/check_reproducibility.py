"""Which run-time settings change CS-HERO's numbers: prints one hash per setting.

    python tools/check_reproducibility.py [--settings NAME ...] [--scenario NAME]
    python tools/check_reproducibility.py --embree RAYS
    python tools/check_reproducibility.py --list

A *probe run* (vision, sonar and grasp physics on four objects at yaws nobody tuned; about
ten seconds) is run once per setting, each in a fresh Python process with the setting's
environment, and hashed bit for bit: the sightings, every raw sonar ray distance, the
Table 4 feature values, the grasps' outcomes and final physics states. It prints a line
per setting with the hash of each stage, whether the whole equals the first setting's
(``default``: this machine as it comes, with hero_sim's start-up pins), and what the child
ran with (OpenBLAS's kernels, numpy's SIMD level of float64 ``arctan2``, the pinned
variables), so a setting a library refused shows.

The settings emulate, on one machine, what differs between x86-64 machines:

* OpenBLAS picks its kernels by CPU when numpy loads (``OPENBLAS_CORETYPE`` forces them:
  Prescott and Sandybridge have no FMA, Haswell and Zen are AVX2 with FMA; a kernel the
  CPU cannot run, such as SkylakeX without AVX-512, kills the process) and its threads by
  core count (``OPENBLAS_NUM_THREADS``);
* numpy picks its SIMD loops by CPU (``NPY_DISABLE_CPU_FEATURES``: X86_V3 is AVX2 + FMA,
  X86_V4 AVX-512);
* glibc's libm picks FMA variants of exp, log, pow, sin, cos... by CPU
  (``GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA`` turns them off: MuJoCo and Python's
  ``math`` call them);
* the ray engine (``HERO_SIM_RAYS=mujoco``: ``mj_multiRay`` instead of Embree);
* Python's string hashing (``PYTHONHASHSEED``), which would show any set-order dependence.

``--scenario NAME`` hashes a whole scenario's result document instead (timing fields
removed, as tests/data/regression/ holds them), e.g. ``quickstart`` (about half a minute
per setting).

``--embree RAYS`` casts RAYS random rays per probe object through Embree devices pinned to
each ISA (through ctypes: ``embreex`` creates its devices without a configuration, and
this Embree build reads no ``.embree4`` file) and counts the rays that hit another
triangle, or at another float32 distance, than with the ISA Embree picks itself.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
import time
from pathlib import Path

#: name -> environment variables of the child process
SETTINGS: dict[str, dict[str, str]] = {
    "default": {},
    "blas-threads-1": {"OPENBLAS_NUM_THREADS": "1"},
    "blas-threads-8": {"OPENBLAS_NUM_THREADS": "8"},
    "blas-Prescott": {"OPENBLAS_CORETYPE": "Prescott"},
    "blas-Sandybridge": {"OPENBLAS_CORETYPE": "Sandybridge"},
    "blas-Haswell": {"OPENBLAS_CORETYPE": "Haswell"},
    "blas-Zen": {"OPENBLAS_CORETYPE": "Zen"},
    "numpy-no-X86_V3": {"NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 AVX512_ICL AVX512_SPR"},
    "numpy-no-X86_V4": {"NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR"},
    "libm-no-FMA": {"GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA"},
    "rays-mujoco": {"HERO_SIM_RAYS": "mujoco"},
    "hashseed-0": {"PYTHONHASHSEED": "0"},
    "hashseed-1": {"PYTHONHASHSEED": "1"},
}
#: Settings that crash or mean nothing on a CPU without these /proc/cpuinfo flags.
NEEDS = {"blas-Haswell": {"avx2", "fma"}, "blas-Zen": {"avx2", "fma"}}
#: The variables hero_sim.startup pins, reported as the child saw them.
PINNABLE = ("OPENBLAS_CORETYPE", "OPENBLAS_NUM_THREADS", "NPY_DISABLE_CPU_FEATURES")

#: (object, yaw deg, sensing positions (in, deg), grasps (procedure, theta deg))
PROBE_CASES = (
    ("soda-can-upright", 23.0, ((6, 0), (12, 90)), (("Front-Wrap", 0), ("Top-Hor-Grip", 0))),
    ("closed-box-11x9x12", 131.0, ((6, 90),), (("Front-Wrap", 90),)),
    ("tumbler-16oz-upright", 287.0, ((6, 180),), (("Top-Pinch", 0),)),
    ("soda-can-lying", 61.0, ((6, 0),), (("Top-Vert-Grip", 90),)),
)


def _fmt(x) -> str:
    """Exact text of a value: floats (and numpy floats) by their hex."""
    if isinstance(x, float):
        return float.hex(x)
    if hasattr(x, "dtype") and getattr(x, "shape", None) == ():
        return _fmt(x.item())
    if isinstance(x, (list, tuple)):
        return "[" + ",".join(_fmt(v) for v in x) + "]"
    if isinstance(x, dict):
        return "{" + ",".join(f"{k}:{_fmt(v)}" for k, v in sorted(x.items())) + "}"
    return repr(x)


class Stages:
    """One sha256 per stage of the probe run, fed in order."""

    def __init__(self, names):
        self.h = {n: hashlib.sha256() for n in names}

    def add(self, stage: str, *items) -> None:
        for it in items:
            if hasattr(it, "tobytes"):
                import numpy as np

                self.h[stage].update(np.ascontiguousarray(it).tobytes())
            else:
                self.h[stage].update(_fmt(it).encode())
            self.h[stage].update(b"|")

    def digests(self) -> dict[str, str]:
        out = {n: h.hexdigest()[:12] for n, h in self.h.items()}
        whole = hashlib.sha256("".join(out.values()).encode())
        out["all"] = whole.hexdigest()[:12]
        return out


def probe_run() -> dict[str, str]:
    """Vision, sonar and grasps on PROBE_CASES; the stages' hashes."""
    import numpy as np

    from hero_sim.grasping import controllers
    from hero_sim.senses import procedures, vision
    from hero_sim.world.catalog import get_object
    from hero_sim.world.scene import World

    st = Stages(("vision", "rays", "features", "grasps"))
    for i, (slug, yaw, positions, grasps) in enumerate(PROBE_CASES):
        world = World(get_object(slug))
        world.place_object(0.01, -0.02, yaw)
        s = vision.observe(world, rng=np.random.default_rng([i, 1]), keep_images=False)
        st.add("vision", s.center, s.axis_deg, s.support_m, s.extent_m, s.symmetries)
        rng = np.random.default_rng(i)
        for d, t in positions:
            for proc in procedures.PROCEDURES.values():
                if proc.min_in <= d <= proc.max_in:
                    r = procedures.run_procedure(world, proc.name, d, t, sighting=s, rng=rng)
                    st.add("features", r.values)
                    for p in r.pings:
                        st.add("rays", p.origin, p.distances, -1.0 if p.range is None else p.range)
        for proc_name, theta in grasps:
            world.place_object(0.01, -0.02, yaw)
            out = controllers.run_grasp(world, proc_name, theta, s)
            st.add("grasps", out.success, out.cause, out.lift_height, out.pushed_mm, out.steps)
            st.add("grasps", world.data.qpos, world.data.qvel)
    return st.digests()


def scenario_run(name: str) -> dict[str, str]:
    """The hash of scenario NAME's result document without its timing fields (what
    tests/data/regression/ holds for the regression scenarios)."""
    import hero_sim
    from hero_sim.results import to_json_text, without_timing

    result = hero_sim.run_scenario(hero_sim.load_scenario(name))
    doc = without_timing(json.loads(to_json_text(result.to_json())))
    text = json.dumps(doc, sort_keys=True).encode()
    return {"all": hashlib.sha256(text).hexdigest()[:12]}


class EmbreeDevice:
    """A triangle scene in an Embree device made with a config string (``isa=sse4.2``),
    through ctypes: ``embreex`` makes its devices without one, and this Embree build reads
    no ``.embree4`` file, so this is the only way to choose the ISA on one machine."""

    def __init__(self, tris, config: str | None):
        import ctypes

        import embreex
        import numpy as np

        path = next((Path(embreex.__file__).parent.parent / "embreex.libs").glob("libembree4*"))
        lib = self.lib = ctypes.CDLL(str(path))
        vp = ctypes.c_void_p
        lib.rtcNewDevice.restype = lib.rtcNewScene.restype = lib.rtcNewGeometry.restype = vp
        lib.rtcSetNewGeometryBuffer.restype = vp
        lib.rtcNewDevice.argtypes = [ctypes.c_char_p]
        lib.rtcNewScene.argtypes = [vp]
        lib.rtcNewGeometry.argtypes = [vp, ctypes.c_int]
        lib.rtcSetNewGeometryBuffer.argtypes = [vp, ctypes.c_int, ctypes.c_uint, ctypes.c_int]
        lib.rtcSetNewGeometryBuffer.argtypes += [ctypes.c_size_t, ctypes.c_size_t]
        lib.rtcCommitGeometry.argtypes = lib.rtcCommitScene.argtypes = [vp]
        lib.rtcAttachGeometry.argtypes = [vp, vp]
        lib.rtcIntersect1.argtypes = [vp, vp, vp]
        self.device = lib.rtcNewDevice(config.encode() if config else None)
        self.scene = lib.rtcNewScene(self.device)
        geom = lib.rtcNewGeometry(self.device, 0)  # RTC_GEOMETRY_TYPE_TRIANGLE
        n = len(tris)
        verts = lib.rtcSetNewGeometryBuffer(geom, 1, 0, 0x9003, 12, 3 * n)  # VERTEX, FLOAT3
        index = lib.rtcSetNewGeometryBuffer(geom, 0, 0, 0x5003, 12, n)  # INDEX, UINT3
        ctypes.memmove(verts, np.ascontiguousarray(tris, np.float32).ctypes.data, 36 * n)
        ctypes.memmove(index, np.arange(3 * n, dtype=np.uint32).ctypes.data, 12 * n)
        lib.rtcCommitGeometry(geom)
        lib.rtcAttachGeometry(self.scene, geom)
        lib.rtcCommitScene(self.scene)
        self.raw = (ctypes.c_byte * 160)()  # one RTCRayHit, 16-byte aligned inside
        base = (ctypes.addressof(self.raw) + 15) // 16 * 16
        self.base = base
        self.f = (ctypes.c_float * 24).from_address(base)
        self.u = (ctypes.c_uint * 24).from_address(base)

    def cast(self, origins, dirs):
        """(primitive ids, -1 for a miss; float32 hit distances) of each ray."""
        import numpy as np

        f, u, miss = self.f, self.u, 0xFFFFFFFF
        prim = np.empty(len(origins), np.int64)
        tfar = np.empty(len(origins), np.float32)
        for k, (o, d) in enumerate(zip(origins.tolist(), dirs.tolist())):
            f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7] = *o, 0.0, *d, 0.0
            f[8], u[9], u[10], u[11], u[17], u[18] = np.inf, miss, 0, 0, miss, miss
            self.lib.rtcIntersect1(self.scene, self.base, None)
            prim[k], tfar[k] = (-1 if u[18] == miss else u[17]), f[8]
        return prim, tfar


def sonar_triangles(world):
    """The world triangles of the sonar's geoms (planes aside), as the ray engine has them."""
    import mujoco
    import numpy as np

    from hero_sim.senses import raycast
    from hero_sim.senses.sonar import SONAR_GROUPS
    from hero_sim.world.visual_meshes import geom_mesh

    m, d = world.model, world.data
    mujoco.mj_kinematics(m, d)
    tris = []
    for g in raycast.ray_geoms(m, SONAR_GROUPS):
        if int(m.geom_type[g]) != mujoco.mjtGeom.mjGEOM_PLANE:
            verts, faces = geom_mesh(m, g)
            world_verts = np.asarray(verts) @ d.geom_xmat[g].reshape(3, 3).T + d.geom_xpos[g]
            tris.append(world_verts[np.asarray(faces)])
    return np.concatenate(tris)


def embree_isas(n: int) -> None:
    """Cast ``n`` random rays at each probe object from sonar-like places through Embree
    devices pinned to each ISA; print how many rays hit another triangle (or at other
    float32 distances) than with the device Embree picks itself."""
    import numpy as np

    from hero_sim.world.catalog import get_object
    from hero_sim.world.scene import World

    configs = ("isa=sse4.2", "isa=avx", "isa=avx2", "threads=1")
    print(f"{'object':22s} {'triangles':>9s}  rays with another triangle (float32 distance)")
    print(f"{'':22s} {'':9s}  " + "  ".join(f"{c:>16s}" for c in configs))
    rng = np.random.default_rng(0)
    for slug, yaw, _, _ in PROBE_CASES:
        world = World(get_object(slug))
        world.place_object(0.01, -0.02, yaw)
        tris = sonar_triangles(world)
        ang, r = rng.uniform(0, 2 * np.pi, n), rng.uniform(0.1, 0.6, n)
        o = np.c_[r * np.cos(ang), r * np.sin(ang), rng.uniform(0.02, 0.4, n)]
        aim = np.c_[rng.normal(0.01, 0.04, n), rng.normal(-0.02, 0.04, n), rng.uniform(0, 0.15, n)]
        dirs = (aim - o) / np.linalg.norm(aim - o, axis=1, keepdims=True)
        o, dirs = o.astype(np.float32), dirs.astype(np.float32)
        p0, t0 = EmbreeDevice(tris, None).cast(o, dirs)
        cells = []
        for config in configs:
            p, t = EmbreeDevice(tris, config).cast(o, dirs)
            moved = int((t.view(np.uint32) != t0.view(np.uint32)).sum())
            cells.append(f"{int((p != p0).sum()):6d} ({moved:6d})")
        print(f"{slug:22s} {len(tris):9d}  " + "  ".join(f"{c:>16s}" for c in cells))
    print(f"(of {n} rays per object; default device: the ISA Embree picks on this CPU)")


def describe() -> dict[str, str]:
    """What this process runs with: numpy's SIMD level of float64 arctan2 (AVX-512 has
    its own), OpenBLAS's kernels, the pinned variables."""
    import ctypes

    import numpy as np
    from numpy._core import _multiarray_umath as um  # the dispatch table, for the report

    info = {"arctan2": um.__cpu_targets_info__.get("arctan2", {}).get("ddd", {}).get("current")}
    libs = Path(np.__file__).parent.parent / "numpy.libs"
    for lib in libs.glob("libscipy_openblas*.so*"):
        blas = ctypes.CDLL(str(lib))
        if hasattr(blas, "scipy_openblas_get_corename64_"):
            fn = blas.scipy_openblas_get_corename64_
            fn.restype = ctypes.c_char_p
            info["blas"] = fn().decode()
    info["env"] = " ".join(f"{k}={os.environ[k]}" for k in PINNABLE if k in os.environ)
    return info


def child(scenario: str | None) -> None:
    import hero_sim  # first, as the CLI does: the package's start-up settings apply

    result = scenario_run(scenario) if scenario else probe_run()
    result.update(describe())
    result["set_by_hero_sim"] = ",".join(hero_sim.startup.PINNED)
    print(json.dumps(result))


def run_setting(name: str, scenario: str | None) -> dict[str, str]:
    env = {**os.environ, **SETTINGS[name]}
    cmd = [sys.executable, __file__, "--child"] + (["--scenario", scenario] if scenario else [])
    p = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if p.returncode != 0:
        return {"error": (p.stderr.strip().splitlines() or [f"exit {p.returncode}"])[-1]}
    return json.loads(p.stdout.strip().splitlines()[-1])


def compare_settings(names: list[str], scenario: str | None) -> None:
    """One line per setting: the stages' hashes, whether the whole is the first's."""
    from hero_sim.startup import cpu_flags

    flags = cpu_flags()
    stages = ("all",) if scenario else ("vision", "rays", "features", "grasps", "all")
    print(f"{'setting':18s} " + " ".join(f"{s:12s}" for s in stages) + "  same  ran with")
    ref = None
    for name in names:
        if not NEEDS.get(name, set()) <= flags:
            print(f"{name:18s} skipped: this CPU lacks {', '.join(sorted(NEEDS[name] - flags))}")
            continue
        t = time.perf_counter()
        r = run_setting(name, scenario)
        if "error" in r:
            print(f"{name:18s} ERROR {r['error']}")
            continue
        ref = ref or r
        same = "yes" if r["all"] == ref["all"] else "NO"
        diff = [s for s in stages[:-1] if r.get(s) != ref.get(s)]
        print(
            f"{name:18s} "
            + " ".join(f"{r.get(s, ''):12s}" for s in stages)
            + f"  {same:4s}  blas={r.get('blas')} arctan2={r.get('arctan2')} {r.get('env')}"
            + f"  ({time.perf_counter() - t:.0f} s)"
            + (f"  differs in: {', '.join(diff)}" if diff and same == "NO" else "")
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--settings", nargs="*", default=list(SETTINGS), choices=list(SETTINGS))
    ap.add_argument("--scenario", default=None, help="hash a whole scenario's result instead")
    ap.add_argument(
        "--embree",
        type=int,
        metavar="RAYS",
        default=0,
        help="instead: cast RAYS rays per object through Embree at each ISA",
    )
    ap.add_argument("--list", action="store_true", help="list the settings and exit")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        child(args.scenario)
    elif args.list:
        for name, env in SETTINGS.items():
            print(f"{name:18s} {' '.join(f'{k}={v}' for k, v in env.items())}")
    elif args.embree:
        embree_isas(args.embree)
    else:
        names = [n for n in args.settings if n != "default"]
        compare_settings(["default", *names], args.scenario)


if __name__ == "__main__":
    main()
