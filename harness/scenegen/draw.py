"""Drawing one random scene: objects on a floor, a camera that frames them, lights above.

Everything is drawn in a unit frame (objects about 0.1 to 2 units, a floor at
y = 0, the camera on a sphere around the content) and then scaled by a random
factor and, for `precision` scenes, moved far from the origin, so scale and
position vary without changing what the image shows. All randomness comes
from the one `numpy.random.Generator` passed in, so a scene is a pure function
of its seed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .meshes import MESH_MAKERS, min_triangle_area
from .profiles import Profile

# A scene is drawn at a scale of 10^U(-1, 2) units: small and large scenes both occur.
SCALE_DECADES = (-1.0, 2.0)
# Share of scenes moved far from the origin (the `precision` word), and how far:
# 10^U(3.05, 4) times about the scene's size (3 region radii), as the suite's
# 1e4-offset scene, and past the precision rule's 1,000 sizes.
PRECISION_SHARE = 0.05
PRECISION_DECADES = (3.05, 4.0)
# Share of scenes drawn around facing mirrors (interreflection) and with a roll.
MIRROR_SCENE_SHARE = 0.3
ROLL_SHARE = 0.25
ROLL_DEGREES = (10.0, 40.0)
PORTRAIT_SHARE = 0.12
FLOOR_SHARE = 0.8
FALLOFF_NONE_SHARE = 0.2
COLOURED_LIGHT_SHARE = 0.5
# Irradiance at the content summed over lights (W/m^2 in the model's units):
# with albedos of 0.4-0.95 this puts lit surfaces at about 0.1-1 in linear sRGB.
IRRADIANCE = (0.6, 1.5)
# A light reaches about this radius (unit frame) around the point below it;
# with many lights over a wide floor, each light's share is scaled by the overlap.
LIGHT_REACH = 3.0
# Weights of the object kinds an analytic or mesh object is drawn from.
KIND_WEIGHTS = {
    "sphere": 3.0,
    "cylinder-finite": 2.0,
    "cylinder-infinite": 1.0,
    "triangle": 2.0,
    "mesh": 1.5,
}
# Infinite cylinders cross the whole view: more than a few make a cage.
MAX_INFINITE_CYLINDERS = 3
# Meshes per scene, and the size from which a mesh is written as binary PLY
# (OBJ text of a large mesh is slow to write and to read).
MAX_MESHES = 4
PLY_FROM_TRIANGLES = 20_000
# Lights stay this far (unit frame) above the content's top and off every object.
LIGHT_CLEARANCE = 0.5
# Placement tries before an object may overlap another one's footprint.
PLACEMENT_TRIES = 30
# A mesh's smallest triangle must exceed the degeneracy bound by this factor
# when it is scaled at draw time (the bound is checked again on the final scene).
MESH_AREA_MARGIN = 2.0


@dataclass
class SceneSpec:
    """A drawn scene: TOML tables as plain values, meshes as arrays, and what was drawn."""

    camera: dict
    render: dict
    materials: dict[str, dict]
    lights: list[dict]
    objects: list[dict]
    meshes: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    scale: float = 1.0
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    roll_degrees: float = 0.0


class _Draw:
    """State while drawing one scene in the unit frame."""

    def __init__(self, rng: np.random.Generator, profile: Profile, name: str) -> None:
        self.rng = rng
        self.profile = profile
        self.name = name
        self.materials: dict[str, dict] = {}
        self.objects: list[dict] = []
        self.meshes: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        self.footprints: list[tuple[float, float, float]] = []  # x, z, radius
        self.mirror_scene = rng.random() < MIRROR_SCENE_SHARE
        self.floor = rng.random() < FLOOR_SHARE
        count = _log_uniform_int(rng, *profile.objects)
        self.count = count
        # The floor disc holding the objects grows as sqrt(count): the same density
        # for 2 or 2,000 objects, with room between them (`spot`).
        self.region = 0.6 + 0.5 * math.sqrt(count)
        azimuth = rng.uniform(0, 2 * math.pi)
        elevation = math.radians(rng.uniform(8, 50))
        self.view = np.array(
            [
                math.cos(elevation) * math.cos(azimuth),
                math.sin(elevation),
                math.cos(elevation) * math.sin(azimuth),
            ]
        )

    # ---- materials ---------------------------------------------------------

    def material(self, role: str, mirror_bias: bool = False, two_sided_share: float = 0.1) -> str:
        """A new material named after the object's role (`sphere-3`): drawn colour, k, sides."""
        rng = self.rng
        name = f"{role}-{len(self.materials)}"
        body: dict = {"color": _colour(rng, rng.uniform(0.2, 0.9), rng.uniform(0.4, 0.95))}
        kind = rng.random()
        if mirror_bias:
            kind = 0.65 + 0.35 * kind
        if kind > 0.85:
            body["reflectivity"] = 1.0
            body["mirror_color"] = _colour(rng, rng.uniform(0, 0.3), rng.uniform(0.7, 1.0))
        elif kind > 0.62:
            body["reflectivity"] = round(float(rng.uniform(0.1, 0.9)), 3)
            if rng.random() < 0.5:
                body["mirror_color"] = _colour(rng, rng.uniform(0, 0.4), rng.uniform(0.6, 1.0))
        if rng.random() < two_sided_share:
            body["two_sided"] = True
        self.materials[name] = body
        return name

    # ---- placement ---------------------------------------------------------

    def spot(self, radius: float) -> tuple[float, float]:
        """A floor position whose disc of `radius` overlaps no earlier footprint, if found."""
        rng = self.rng
        prints = np.array(self.footprints).reshape(-1, 3)
        for _ in range(PLACEMENT_TRIES):
            r = self.region * math.sqrt(rng.random())
            a = rng.uniform(0, 2 * math.pi)
            x, z = r * math.cos(a), r * math.sin(a)
            gaps = np.hypot(prints[:, 0] - x, prints[:, 1] - z) - prints[:, 2] - radius
            if not (gaps < 0).any():
                break
        self.footprints.append((x, z, radius))
        return x, z

    def add(self, body: dict) -> None:
        self.objects.append(body)

    # ---- objects -----------------------------------------------------------

    def sphere(self) -> None:
        rng = self.rng
        r = rng.uniform(0.2, 0.7)
        x, z = self.spot(r)
        y = r + (rng.uniform(0.1, 1.0) if rng.random() < 0.3 or not self.floor else 0.0)
        self.add(
            {
                "type": "sphere",
                "center": [x, y, z],
                "radius": r,
                "material": self.material("sphere", self.mirror_scene),
            }
        )

    def finite_cylinder(self) -> None:
        rng = self.rng
        r, length = rng.uniform(0.1, 0.45), rng.uniform(0.4, 1.8)
        mode = rng.random()
        if mode < 0.5:  # upright
            axis = np.array([0.0, 1.0, 0.0])
        elif mode < 0.8:  # lying on the floor
            a = rng.uniform(0, 2 * math.pi)
            axis = np.array([math.cos(a), 0.0, math.sin(a)])
        else:  # leaning
            axis = _unit(rng.normal(size=3) * [1, 0, 1] + [0, rng.uniform(0.4, 1.5), 0])
        x, z = self.spot(length / 2 + r)
        if axis[1] == 0.0:  # lying: its middle at height r
            middle = np.array([x, r, z])
            p0, p1 = middle - axis * length / 2, middle + axis * length / 2
        else:  # standing or leaning on its foot
            p0 = np.array([x, 0.0 if self.floor else rng.uniform(0, 1), z])
            p1 = p0 + axis * length
        if rng.random() < 0.5:
            p0, p1 = p1, p0
        caps = bool(rng.random() < 0.5)
        self.add(
            {
                "type": "cylinder",
                "p0": list(p0),
                "p1": list(p1),
                "radius": r,
                "caps": caps,
                "material": self.material("cylinder", self.mirror_scene, 0.1 if caps else 0.4),
            }
        )

    def infinite_cylinder(self) -> None:
        rng = self.rng
        r = rng.uniform(0.05, 0.3)
        axis = str(rng.choice(["x", "y", "z"]))
        if axis == "y":
            x, z = self.spot(r)
            center = [x, 0.0, z]
        else:
            across = rng.uniform(-self.region, self.region)
            height = r + (rng.uniform(0, 1.5) if rng.random() < 0.5 else 0.0)
            center = [0.0, height, across] if axis == "x" else [across, height, 0.0]
        self.add(
            {
                "type": "cylinder",
                "axis": axis,
                "center": center,
                "radius": r,
                "material": self.material("pipe", self.mirror_scene),
            }
        )

    def triangle(self) -> None:
        rng = self.rng
        half, height = rng.uniform(0.3, 1.0), rng.uniform(0.5, 1.8)
        x, z = self.spot(half)
        yaw = rng.uniform(0, 2 * math.pi)
        side = np.array([math.cos(yaw), 0.0, math.sin(yaw)])
        base = np.array([x, 0.0 if self.floor else rng.uniform(0, 1), z])
        apex = base + [0, height, 0] + side * rng.uniform(-0.5, 0.5) * half
        v = [base - side * half, base + side * half, apex]
        # Most triangles face the camera; the rest show their (black, or two-sided) back.
        facing = rng.random() < 0.7
        if (np.cross(v[1] - v[0], v[2] - v[0]) @ self.view > 0) != facing:
            v[1], v[2] = v[2], v[1]
        two = 0.2 if facing else 0.6
        self.add(
            {
                "type": "triangle",
                "vertices": [list(p) for p in v],
                "material": self.material("triangle", self.mirror_scene, two),
            }
        )

    def mesh(self, budget: int) -> int:
        """Add a mesh of at most `budget` triangles; returns the triangles used."""
        rng = self.rng
        maker = str(rng.choice(list(MESH_MAKERS)))
        if budget > 100_000 and rng.random() < 0.7:
            maker = "fins"
        # The first mesh takes most of the scene's budget, later ones what is left.
        share = rng.uniform(0.5, 1.0) if not self.meshes else rng.uniform(0.05, 1.0)
        triangles = max(20, int(budget * share))
        v, f = MESH_MAKERS[maker](triangles, rng)
        size = rng.uniform(0.5, 1.2)
        # Large meshes are scaled up so that their smallest triangle stays clear of
        # the degeneracy bound against the whole scene's size (about 3 region radii).
        need = math.sqrt(MESH_AREA_MARGIN * 1e-6 / min_triangle_area(v, f)) * 3 * self.region
        size = min(max(size, need), self.region)
        if maker == "mixed-winding" or (maker == "terrain" and rng.random() < 0.5):
            v = v @ _rotation_x(-math.pi / 2).T  # stood up as a wall facing -z
        v = v @ _rotation_y(rng.uniform(0, 2 * math.pi)).T * size
        x, z = self.spot(size)
        lift = rng.uniform(0.2, 0.8) if maker in ("terrain", "mixed-winding") else 0.0
        v = v + [x, -v[:, 1].min() + lift, z]
        suffix = ".obj" if rng.random() < 0.5 and len(f) < PLY_FROM_TRIANGLES else ".ply"
        name = f"{self.name}-mesh{len(self.meshes)}{suffix}"
        self.meshes[name] = (v, f)
        two = 0.5 if maker in ("terrain", "mixed-winding") else 0.15
        self.add(
            {
                "type": "mesh",
                "file": name,
                "material": self.material("mesh", self.mirror_scene, two),
            }
        )
        return len(f)

    # ---- planes ------------------------------------------------------------

    def planes(self) -> None:
        rng = self.rng
        if self.floor:
            normal = [0.0, 1.0, 0.0]
            if rng.random() < 0.15:
                normal = list(_unit([rng.uniform(-0.1, 0.1), 1.0, rng.uniform(-0.1, 0.1)]))
            floor = self.material("floor", self.mirror_scene and rng.random() < 0.6, 0.05)
            self.add({"type": "plane", "normal": normal, "d": 0.0, "material": floor})
        view = _unit(self.view * [1, 0, 1])
        if rng.random() < 0.2:  # a back wall behind the content, facing the camera
            self.add(
                {
                    "type": "plane",
                    "normal": list(view),
                    "d": self.region + 1.0,
                    "material": self.material("wall", False, 0.0),
                }
            )
        if self.mirror_scene and rng.random() < 0.5:  # facing mirror walls either side
            side = np.cross([0.0, 1.0, 0.0], view)
            for sign in (1.0, -1.0):
                wall = self.material("mirror-wall", True, 0.0)
                self.add(
                    {
                        "type": "plane",
                        "normal": list(-sign * side),
                        "d": self.region + 0.5,
                        "material": wall,
                    }
                )


def draw_scene(rng: np.random.Generator, profile: Profile, name: str) -> SceneSpec:
    """Draw one scene of `profile`; mesh files are named after `name`."""
    d = _Draw(rng, profile, name)
    d.planes()
    budget = min(profile.max_triangles, _log_uniform_int(rng, 100, profile.max_triangles))
    kinds, weights = list(KIND_WEIGHTS), np.array(list(KIND_WEIGHTS.values()))
    analytic = max(1, d.count - len(d.objects))
    pipes = 0
    for _ in range(analytic):
        kind = str(rng.choice(kinds, p=weights / weights.sum()))
        if kind == "cylinder-infinite":
            pipes += 1
            kind = kind if pipes <= MAX_INFINITE_CYLINDERS else "sphere"
        if kind == "mesh":
            if budget >= 20 and len(d.meshes) < MAX_MESHES:
                budget -= d.mesh(budget)
            continue
        {
            "sphere": d.sphere,
            "cylinder-finite": d.finite_cylinder,
            "cylinder-infinite": d.infinite_cylinder,
            "triangle": d.triangle,
        }[kind]()
    if not d.footprints:
        d.sphere()
    centre, radius = _content_bounds(d)
    camera, roll = _camera(rng, profile, d.view, centre, radius)
    # A pipe across the view that holds the camera would show only its inside.
    d.objects = [b for b in d.objects if not _inside_any(np.array(camera["position"]), [b])]
    render = _render_settings(rng, profile, d)
    lights = _lights(rng, profile, d, centre, render.get("falloff") == "none")
    spec = SceneSpec(camera, render, d.materials, lights, d.objects, d.meshes, roll_degrees=roll)
    return _place(rng, spec, 3 * d.region)


# ---- camera, lights, settings ----------------------------------------------------


def _content_bounds(d: _Draw) -> tuple[np.ndarray, float]:
    """Centre and radius of a sphere around the finite content (footprints and heights)."""
    points = [np.array([x, 0.0, z]) for x, z, _ in d.footprints]
    centre = np.mean(points, axis=0)
    centre[1] = 0.6
    radius = max(
        np.hypot(p[0] - centre[0], p[2] - centre[2]) + r
        for p, (_, _, r) in zip(points, d.footprints, strict=True)
    )
    return centre, max(radius, 1.0)


def _resolution(rng: np.random.Generator, profile: Profile) -> tuple[int, int]:
    aspect = float(rng.choice([4 / 3, 16 / 9, 1.0, 3 / 2, 2.0]))
    if rng.random() < PORTRAIT_SHARE:
        aspect = 1 / aspect
    (wlo, whi), (hlo, hhi) = profile.width, profile.height
    width = int(rng.integers(wlo, whi + 1))
    height = int(np.clip(round(width / aspect), hlo, hhi))
    width = int(np.clip(round(height * aspect), wlo, whi))
    return width, height


def _camera(
    rng: np.random.Generator, profile: Profile, view: np.ndarray, centre: np.ndarray, radius: float
) -> tuple[dict, float]:
    width, height = _resolution(rng, profile)
    fov = float(rng.uniform(30, 75))
    half_x = math.radians(fov) / 2
    half_y = math.atan(math.tan(half_x) * height / width)
    distance = radius / math.sin(min(half_x, half_y)) * rng.uniform(0.6, 0.95)
    look_at = centre + rng.normal(size=3) * 0.1 * radius
    up = np.array([0.0, 1.0, 0.0])
    roll = 0.0
    if rng.random() < ROLL_SHARE:
        roll = float(rng.uniform(*ROLL_DEGREES) * rng.choice([-1.0, 1.0]))
        forward = -view
        flat_up = _unit(up - forward * (up @ forward))
        side = np.cross(forward, flat_up)
        a = math.radians(roll)
        up = flat_up * math.cos(a) + side * math.sin(a)
    camera = {
        "position": list(centre + view * distance),
        "look_at": list(look_at),
        "up": list(up),
        "fov": round(fov, 2),
        "width": width,
        "height": height,
    }
    return camera, roll


def _lights(
    rng: np.random.Generator, profile: Profile, d: _Draw, centre: np.ndarray, no_falloff: bool
) -> list[dict]:
    """1 light in 30% of scenes, else log-uniform in the profile's range, above the content.

    Intensities share the irradiance drawn for the content; with inverse-square
    falloff a light's share is scaled by pi h^2 (h its height above the floor).
    """
    count = 1 if rng.random() < 0.3 else _log_uniform_int(rng, *profile.lights)
    overlap = float(np.clip(count * (LIGHT_REACH / d.region) ** 2, 1.0, count))
    total = rng.uniform(*IRRADIANCE)
    shares = rng.dirichlet(np.ones(count)) * count / overlap
    lights = []
    for share in shares:
        position = _light_position(rng, d, centre)
        light: dict = {"position": list(position)}
        if rng.random() < COLOURED_LIGHT_SHARE:
            light["color"] = _colour(rng, rng.uniform(0.4, 1.0), 1.0)
        spread = 1.0 if no_falloff else math.pi * max(position[1], 0.5) ** 2
        light["intensity"] = float(total * share * spread)
        lights.append(light)
    return lights


def _light_position(rng: np.random.Generator, d: _Draw, centre: np.ndarray) -> np.ndarray:
    """A point above the content, clear of every object by LIGHT_CLEARANCE.

    An occluder next to a light is a known divergence of the reference (its
    shadow rays start an offset away from the light), so lights keep clear.
    """
    top = _content_top(d)
    for _ in range(PLACEMENT_TRIES):
        r = d.region * math.sqrt(rng.random())
        a = rng.uniform(0, 2 * math.pi)
        p = np.array([centre[0] + r * math.cos(a), 0.0, centre[2] + r * math.sin(a)])
        p[1] = top + LIGHT_CLEARANCE + rng.uniform(0.0, 2.0) + 0.3 * d.region
        if not _inside_any(p, d.objects, LIGHT_CLEARANCE):
            break
    return p


def _content_top(d: _Draw) -> float:
    """The highest point of the finite objects and horizontal pipes (unit frame)."""
    tops = [1.0]
    for body in d.objects:
        if body["type"] == "sphere" or (body["type"] == "cylinder" and "axis" in body):
            if body.get("axis") != "y":
                tops.append(body["center"][1] + body["radius"])
        elif body["type"] == "cylinder":
            tops.append(max(body["p0"][1], body["p1"][1]) + body["radius"])
        elif body["type"] == "triangle":
            tops.append(max(v[1] for v in body["vertices"]))
        elif body["type"] == "mesh":
            tops.append(float(d.meshes[body["file"]][0][:, 1].max()))
    return max(tops)


def _render_settings(rng: np.random.Generator, profile: Profile, d: _Draw) -> dict:
    reflective = any(m.get("reflectivity", 0) > 0 for m in d.materials.values())
    lo = 5 if d.mirror_scene else 2
    depth = int(rng.integers(lo, profile.max_depth + 1)) if reflective else int(rng.integers(1, 5))
    side = int(rng.integers(profile.spp_sides[0], profile.spp_sides[1] + 1))
    render: dict = {"spp": side * side, "max_depth": depth}
    if rng.random() < 0.5:
        render["background"] = _colour(rng, rng.uniform(0, 0.6), rng.uniform(0, 0.15))
    if rng.random() < FALLOFF_NONE_SHARE:
        render["falloff"] = "none"
    return render


# ---- scale and offset -------------------------------------------------------------


def _place(rng: np.random.Generator, spec: SceneSpec, size: float) -> SceneSpec:
    """Scale the unit-frame scene by 10^U(SCALE_DECADES) and, for some, move it far away."""
    s = 10 ** rng.uniform(*SCALE_DECADES)
    o = np.zeros(3)
    if rng.random() < PRECISION_SHARE:
        o = _unit(rng.normal(size=3)) * s * size * 10 ** rng.uniform(*PRECISION_DECADES)
    at = lambda p: list(np.asarray(p) * s + o)  # noqa: E731
    cam = spec.camera
    cam["position"], cam["look_at"] = at(cam["position"]), at(cam["look_at"])
    falloff = spec.render.get("falloff", "inverse-square")
    for light in spec.lights:
        light["position"] = at(light["position"])
        if falloff == "inverse-square":
            light["intensity"] *= s * s
    for body in spec.objects:
        _place_object(body, s, o, at)
    spec.meshes = {k: (v * s + o, f) for k, (v, f) in spec.meshes.items()}
    spec.scale, spec.offset = s, (float(o[0]), float(o[1]), float(o[2]))
    return spec


def _place_object(body: dict, s: float, o: np.ndarray, at) -> None:
    if "radius" in body:
        body["radius"] *= s
    for key in ("center", "p0", "p1"):
        if key in body:
            body[key] = at(body[key])
    if "vertices" in body:
        body["vertices"] = [at(p) for p in body["vertices"]]
    if body["type"] == "plane":
        body["d"] = float(body["d"] * s - np.asarray(body["normal"]) @ o)


# ---- small helpers --------------------------------------------------------------------


def _inside_any(p: np.ndarray, objects: list[dict], margin: float = 0.0) -> bool:
    """Whether `p` lies within `margin` plus 20% of the radius of a sphere or cylinder."""
    for body in objects:
        reach = body.get("radius", 0.0) * 1.2 + margin
        if body["type"] == "sphere":
            if np.linalg.norm(p - body["center"]) < reach:
                return True
        elif body["type"] == "cylinder" and "axis" in body:
            keep = np.array([c != body["axis"] for c in "xyz"])
            if np.linalg.norm((p - body["center"])[keep]) < reach:
                return True
        elif body["type"] == "cylinder":
            a, b = np.asarray(body["p0"]), np.asarray(body["p1"])
            t = np.clip((p - a) @ (b - a) / ((b - a) @ (b - a)), 0, 1)
            if np.linalg.norm(p - a - t * (b - a)) < reach:
                return True
    return False


def _log_uniform_int(rng: np.random.Generator, lo: int, hi: int) -> int:
    """An integer in [lo, hi] whose logarithm is uniform: as many 1-10 as 100-1000."""
    if hi <= lo:
        return lo
    return int(min(hi, math.floor(math.exp(rng.uniform(math.log(lo), math.log(hi + 1))))))


def _colour(rng: np.random.Generator, saturation: float, value: float) -> list[float]:
    """An RGB colour of random hue with the given HSV saturation and value."""
    h = rng.uniform(0, 6)
    c = value * saturation
    x = c * (1 - abs(h % 2 - 1))
    rgb = [(c, x, 0), (x, c, 0), (0, c, x), (0, x, c), (x, 0, c), (c, 0, x)][int(h) % 6]
    return [round(float(ch + value - c), 3) for ch in rgb]


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def _rotation_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rotation_x(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
