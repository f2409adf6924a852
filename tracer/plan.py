"""What the renderer needs for a scene, and why: the specialisations it makes.

Model only what a scene needs: a scene whose only object is convex (or a lone
plane or triangle) with a one-sided material cannot shadow itself, so no
shadow rays are traced; where the scene's triangles are one mesh lying behind
each of its facets (a convex mesh), shadow rays leaving its front faces skip
its BVH; a scene without reflective materials traces no reflected rays;
triangles go into a BVH, and so do the spheres and the finite cylinders of a
scene with many of them (a BVH per kind, primitive_bvh.h); the rest of the
analytic primitives are tested in a flat loop by kind; camera and shadow rays
test only the bounded primitives that lie in their direction from the camera
or their light (direction grids, the core's direction_grid.h), and so do camera
rays reflected off a mirror plane, from the camera's image across it
(mirror_grid.h). `tracer render --explain` prints the plan.
"""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import dataclass

from . import _core
from .convexity import lies_behind_its_facets
from .numerics import numerics_flags
from .scene import FiniteCylinder, InfiniteCylinder, Mesh, Plane, Scene, Sphere, Triangle

# A lone object of these kinds cannot occlude a light from a point of its own
# front side: each is convex, or flat, or (an open finite cylinder) a subset of
# a convex surface whose inside is a one-sided back face.
_SELF_UNSHADOWED = (Sphere, Plane, InfiniteCylinder, FiniteCylinder, Triangle)

# The most spheres, finite and infinite cylinders a direction grid takes (the
# core's DirectionGrid::kMaxPrimitives): its build tests each in each of its 6144 cells.
GRID_MAX_PRIMITIVES: int = _core.GRID_MAX_PRIMITIVES
# The most reflective planes given a mirror grid (the core's Scene::kMaxMirrorGrids).
MIRROR_GRID_MAX_PLANES: int = _core.MIRROR_GRID_MAX_PLANES
# The fewest spheres (or finite cylinders) that get a BVH of their own: the core's
# constant, read from it. A test lowers it to put every scene's kinds in BVHs.
PRIMITIVE_BVH_MIN: int = _core.PRIMITIVE_BVH_MIN


@dataclass(frozen=True)
class Plan:
    shadow_rays: bool
    shadow_reason: str
    reflection: bool
    reflection_reason: str
    analytic: int
    triangles: int
    # Shadow rays leaving the mesh's front faces skip its triangles (convexity.py).
    mesh_behind_facets: bool = False
    precision: str = "double"
    # Camera and shadow rays test only the bounded primitives in their direction.
    direction_grids: bool = False
    grid_reason: str = ""
    # Reflective planes whose reflections of camera rays look their candidates up
    # by direction from the camera's mirror image (the core's mirror_grid.h).
    mirror_planes: int = 0
    # A kind with at least this many spheres or finite cylinders goes into a BVH of
    # its own (0: none); the kinds that do, by name.
    primitive_bvh_min: int = 0
    primitive_bvh_kinds: tuple[str, ...] = ()


# The specialisations by name, for turning one off at a time (the bench does).
SPECIALISATIONS = ("no-shadow-rays", "mesh-behind-facets", "direction-grids", "primitive-bvh")


def make_plan(
    scene: Scene, specialise: bool | Collection[str] = True, numerics: str = "robust"
) -> Plan:
    """The plan for `scene` under `numerics`. `specialise` is True (every
    specialisation the scene allows), False (none) or the names of those allowed
    (`SPECIALISATIONS`): the bench turns them off to measure them."""
    allowed = _allowed(specialise)
    objects = scene.objects
    lone = objects[0] if len(objects) == 1 else None
    if "no-shadow-rays" not in allowed:
        shadow, why = True, "specialisation off"
    elif numerics != "robust":
        # A textbook mode's own offsets and tests let a surface shadow itself
        # (acne): what that mode is there to show, so its shadow rays are traced.
        shadow, why = True, f"{numerics} numerics: a surface may shadow itself"
    elif lone is not None and isinstance(lone, _SELF_UNSHADOWED):
        if scene.material_of(lone).two_sided:
            shadow, why = True, "the only object is two-sided: its back can shadow its front"
        else:
            shadow, why = False, f"the only object, a {lone.kind}, cannot shadow itself"
    else:
        shadow, why = True, f"{len(objects)} objects can occlude each other"
    reflective = [m for m in {o.material for o in objects} if scene.materials[m].reflectivity > 0]
    depth = scene.render.max_depth
    reflection = bool(reflective) and depth > 1
    if reflection:
        reason = f"materials {', '.join(sorted(reflective))} reflect, up to {depth} surfaces"
    else:
        reason = "no material reflects" if not reflective else "max_depth is 1"
    triangles = sum(
        len(o.faces) if isinstance(o, Mesh) else 1
        for o in objects
        if isinstance(o, Mesh | Triangle)
    )
    analytic = sum(not isinstance(o, Mesh | Triangle) for o in objects)
    behind = "mesh-behind-facets" in allowed and shadow and _sole_mesh_behind_its_facets(objects)
    grids, grid_why = _direction_grids(objects, "direction-grids" in allowed)
    mirrors = sum(isinstance(o, Plane) and o.material in reflective for o in objects)
    bvh_min, bvh_kinds = _primitive_bvhs(objects, "primitive-bvh" in allowed, numerics)
    return Plan(
        shadow,
        why,
        reflection,
        reason,
        analytic,
        triangles,
        behind,
        direction_grids=grids,
        grid_reason=grid_why,
        mirror_planes=min(mirrors, MIRROR_GRID_MAX_PLANES) if grids and reflection else 0,
        primitive_bvh_min=bvh_min,
        primitive_bvh_kinds=bvh_kinds,
    )


def _allowed(specialise: bool | Collection[str]) -> frozenset[str]:
    if specialise is True or specialise is False:
        return frozenset(SPECIALISATIONS if specialise else ())
    names = frozenset(specialise)
    if unknown := names - set(SPECIALISATIONS):
        raise ValueError(
            f"unknown specialisation {sorted(unknown)[0]!r}; expected some of "
            + ", ".join(SPECIALISATIONS)
        )
    return names


def _direction_grids(objects, specialise: bool) -> tuple[bool, str]:
    """Whether camera and shadow rays look their candidates up by direction, and why."""
    cullable = sum(isinstance(o, Sphere | FiniteCylinder | InfiniteCylinder) for o in objects)
    has_triangles = any(isinstance(o, Mesh | Triangle) for o in objects)
    if not specialise:
        return False, "specialisation off"
    if cullable > GRID_MAX_PRIMITIVES:
        return False, f"{cullable} spheres and cylinders, over {GRID_MAX_PRIMITIVES}"
    if not cullable and not has_triangles:
        return False, "nothing to cull: planes only"
    return True, f"{cullable} spheres and cylinders" + (
        " and the triangles' BVH" if has_triangles else ""
    )


def _primitive_bvhs(objects, specialise: bool, numerics: str) -> tuple[int, tuple[str, ...]]:
    """The core's primitive_bvh_min setting, and the kinds that get a BVH by it.
    The tutorial's float tests can hit outside a box, so that mode keeps its loops."""
    if not specialise or numerics_flags(numerics)[0]:
        return 0, ()
    kinds = [o.kind for o in objects]
    bounded = ("sphere", "cylinder-finite")
    return PRIMITIVE_BVH_MIN, tuple(k for k in bounded if kinds.count(k) >= PRIMITIVE_BVH_MIN)


def _sole_mesh_behind_its_facets(objects) -> bool:
    """Whether the scene's triangles are one object lying behind each of its facets."""
    meshes = [o for o in objects if isinstance(o, Mesh | Triangle)]
    if len(meshes) != 1:
        return False
    if isinstance(meshes[0], Triangle):
        return True  # flat
    return lies_behind_its_facets(meshes[0].vertices, meshes[0].faces)


def _grid_line(plan: Plan, numerics: str) -> str:
    if plan.direction_grids and numerics_flags(numerics)[0]:
        return "direction grids: none, the tutorial's float tests can hit outside a bound"
    if not plan.direction_grids:
        return f"direction grids: none, {plan.grid_reason}"
    mirrors = (
        f"; reflections of camera rays off {plan.mirror_planes} mirror plane"
        + ("s" if plan.mirror_planes > 1 else "")
        + " test only what lies in their direction from the camera's image"
        if plan.mirror_planes
        else ""
    )
    return (
        "direction grids: camera and shadow rays test only what lies in their direction "
        f"({plan.grid_reason}; planes always){mirrors}"
    )


_KIND_PLURALS = {"sphere": "spheres", "cylinder-finite": "finite cylinders"}


def _analytic_line(plan: Plan) -> str:
    if not plan.primitive_bvh_kinds:
        return f"analytic primitives: {plan.analytic}, tested in a flat loop by kind (no BVH)"
    kinds = " and ".join(_KIND_PLURALS[k] for k in plan.primitive_bvh_kinds)
    return (
        f"analytic primitives: {plan.analytic}; the {kinds} in a BVH per kind "
        f"(a kind of at least {plan.primitive_bvh_min} gets one), the rest in a flat loop by kind"
    )


def explain(plan: Plan, adaptive: bool, numerics: str, threads: int | None) -> list[str]:
    """The plan as lines a person reads."""
    return [
        f"precision: {plan.precision} throughout (numerics '{numerics}')",
        _analytic_line(plan),
        f"triangles: {plan.triangles}"
        + (
            f", in a binned-SAH BVH of 4-wide nodes ({_core.box_test()} box tests), watertight test"
            if plan.triangles
            else ""
        )
        + (
            "; one mesh lying behind each of its facets: shadow rays leaving it skip its BVH"
            if plan.mesh_behind_facets
            else ""
        ),
        ("shadow rays: traced, " if plan.shadow_rays else "shadow rays: none, ")
        + plan.shadow_reason,
        ("reflected rays: traced, " if plan.reflection else "reflected rays: none, ")
        + plan.reflection_reason,
        _grid_line(plan, numerics),
        "sampling: "
        + (
            "adaptive (pilot at pixel corners and centres, a quarter of the spp beside "
            "edges and on soft ones, the full spp at edges)"
            if adaptive
            else "stratified n x n"
        ),
        f"threads: {threads or 'all cores'}; the image does not depend on them",
    ]
