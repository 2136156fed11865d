"""Grasp recipes from geometry, for part models that have none: the gripper closes on two
parallel faces (planar faces or the two sides of a round part) that fit its stroke, as
close to the centre of mass as the part allows, and approaches along the part's mating
axis (else from above) on a path that no part blocks in the assembled state.

Candidate closing directions are the normals of the mesh's largest flat facets and its
principal axes; along each, rays from the centre of mass find the outermost surface on
both sides, which must face along that direction (parallel faces). The grasp is the
centre between them; the pair whose centre is nearest the centre of mass wins. For a
Robotiq 2F-85 the fingers closed to that width at the part's assembled pose (the twin's
finger model, `planning.finger_clearance`, TCP `TCP_DEPTH_2F85` from the flange) must clear
every other part of the assembled design (as the approach corridor, the worst case of any
sequence) within the design's tolerance; where they do not, the rays start from points
moved along the approach axis, nearest first (`GraspOptions.shift_step`), so a pin pressed
into a plate is grasped toward its free end.
Recipes written here carry `generated: true`. Lengths [m], poses relative to the part
origin, TCP +z the approach, +y the closing direction.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import trimesh

from fcm.design import Design, Part
from fcm.mesh import part_mesh
from fcm.pose import Pose
from fcm.recipe import Recipe, RecipeBook
from fcm.tooling import Gripper, ToolingDatabase
from planning.finger_clearance import TCP_DEPTH_2F85, FingerClash, FingerClearance, is_2f85
from planning.raycast import ray_triangles

MIN_WIDTH_M = 0.001
PARALLEL = 0.999
"""|cos| between a surface normal and the closing direction for a face to count as parallel."""


@dataclass(frozen=True)
class GraspOptions:
    """clearance: fingers start this far outside each face [m]; corridor: length of the
    approach path checked above the grasp [m]; approach_distance: the recipe's [m]."""


    clearance: float = 0.002
    corridor: float = 0.12
    approach_distance: float = 0.06
    shift_step: float = 0.001
    """Step [m] of the grasp's shift along the approach axis when the closed fingers meet a part
    (at most `shift_steps` each way)."""
    shift_steps: int = 60


@dataclass
class GraspReport:
    """Per part model: the recipe written or why none was (`skipped`)."""

    recipes: list[Recipe] = field(default_factory=list)
    skipped: dict[str, str] = field(default_factory=dict)


def _preferred_approach(design: Design, part: Part) -> np.ndarray:
    r = part.pose.rotation()
    for j in design.joints:
        if part.id in j.parts and j.axis is not None:
            return r.T @ np.asarray(j.axis, dtype=float)
    return r.T @ np.array([0.0, 0.0, -1.0])


def _candidates(mesh: trimesh.Trimesh) -> list[np.ndarray]:
    dirs: list[np.ndarray] = [np.eye(3)[k] for k in range(3)]  # the part frame's axes first
    if len(mesh.facets):
        order = np.argsort(mesh.facets_area)[::-1][:12]
        dirs += [np.asarray(mesh.facets_normal[i], dtype=float) for i in order]
    dirs += [np.asarray(v, dtype=float) for v in mesh.principal_inertia_vectors]
    unique: list[np.ndarray] = []
    for d in dirs:
        d = d / np.linalg.norm(d)
        if not any(abs(float(d @ u)) > PARALLEL for u in unique):
            unique.append(d)
    return unique


def ray_hits(mesh: trimesh.Trimesh, origin: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Distances [m] along the unit `d` from `origin` at which the ray crosses `mesh`, and
    the triangle crossed at each (`planning.raycast`)."""
    return ray_triangles(np.asarray(mesh.triangles, dtype=float), origin, d, min_t=1e-9, eps=1e-15)


def _outermost(mesh: trimesh.Trimesh, origin: np.ndarray, d: np.ndarray) -> tuple[float, np.ndarray] | None:
    t, tri = ray_hits(mesh, origin, d)
    if len(t) == 0:
        return None
    k = int(np.argmax(t))
    return float(t[k]), np.asarray(mesh.face_normals[tri[k]], dtype=float)


def _corridor_free(scene: trimesh.Trimesh, points: list[np.ndarray], up: np.ndarray, length: float) -> bool:
    return all(not np.any(ray_hits(scene, pt, up)[0] <= length) for pt in points)


def clean(p: Pose) -> Pose:
    """`p` rounded (1e-9 m, 1e-12) without negative zeros."""
    return Pose(position=tuple(round(float(c), 9) + 0.0 for c in p.position),
                quaternion=tuple(round(float(c), 12) + 0.0 for c in p.quaternion))


def grasp_for(design: Design, design_file: Path, part: Part, gripper: Gripper,
              options: GraspOptions = GraspOptions(), clearance: FingerClearance | None = None) -> tuple[Pose | None, str]:
    """The grasp of `part` by `gripper` (TCP pose relative to the part origin), or None
    and why. `clearance`: the design's parts for the fingers' test (built here if None)."""
    if gripper.stroke is None:
        return None, f"gripper '{gripper.model}' has no stroke"
    mesh = part_mesh(design, design_file, part)
    com = np.asarray(mesh.center_mass if mesh.is_volume else mesh.centroid, dtype=float)
    others = [part_mesh(design, design_file, p, placed=True) for p in design.parts]
    world = trimesh.Trimesh(np.vstack([o.vertices for o in others]),
                            np.vstack([o.faces + sum(len(x.vertices) for x in others[:i]) for i, o in enumerate(others)]),
                            process=False)
    m = part.pose.matrix()
    a0 = _preferred_approach(design, part)
    fingers = _Fingers(clearance or FingerClearance(design, design_file), part, design) if is_2f85(gripper.model) else None
    extent = float(np.max(mesh.extents))
    shifts = [0.0] + [k * options.shift_step * sgn for k in range(1, options.shift_steps + 1) for sgn in (-1.0, 1.0)
                      if k * options.shift_step <= extent]
    best: tuple[float, float, Pose] | None = None
    last_clash: tuple[np.ndarray, float] | None = None
    why = f"no pair of parallel faces within the {gripper.stroke * 1000:g} mm stroke"
    for n in _candidates(mesh):
        a = a0 - n * float(a0 @ n)
        if np.linalg.norm(a) < 0.5:  # the approach would be along the closing direction
            if _pair(mesh, com, n, gripper.stroke) is not None:
                why = "the only fitting faces face the approach direction"
            continue
        a /= np.linalg.norm(a)
        for shift in shifts:  # from the centre of mass, then toward either end of the approach axis
            origin = com + a * shift
            pair = _pair(mesh, origin, n, gripper.stroke)
            if pair is None:
                continue
            plus, minus = pair
            width = plus + minus
            centre = origin + n * (plus - minus) / 2
            tips = [centre + n * (width / 2 + options.clearance), centre - n * (width / 2 + options.clearance)]
            placed = [m[:3, :3] @ f + m[:3, 3] for f in tips]
            if not _corridor_free(world, placed, -(m[:3, :3] @ a), options.corridor):
                if shift == 0.0:  # as without the fingers' test: this closing direction is out
                    why = "every fitting pair of faces has its approach blocked by a part"
                    break
                continue
            tcp = np.eye(4)
            tcp[:3, 1], tcp[:3, 2] = n, a
            tcp[:3, 0] = np.cross(n, a)
            tcp[:3, 3] = np.round(centre, 9)
            if fingers is not None and fingers.clash(tcp, width) is not None:
                last_clash = (tcp, width)
                continue
            score = (float(np.linalg.norm(centre - com)), width)
            if best is None or score < best[:2]:
                best = (score[0], score[1], clean(Pose.from_matrix(tcp)))
            break  # the nearest shift that clears, for this closing direction
    if best is None and fingers is not None and last_clash is not None:
        clash = fingers.clash(*last_clash, exact=True)
        if clash is not None:
            why = (f"the fingers closed on it ({last_clash[1] * 1000:.3g} mm) at its assembled pose go into part "
                   f"{clash.part} (finger {clash.finger}, {clash.depth * 1000:.2g} mm deep) at every fitting grasp")
    return (best[2], "") if best is not None else (None, why)


def _pair(mesh: trimesh.Trimesh, origin: np.ndarray, n: np.ndarray, stroke: float) -> tuple[float, float] | None:
    """Distances [m] from `origin` to the outermost surface along +n and -n, when both face
    along n (parallel faces) and the width fits `stroke`; else None."""
    plus, minus = _outermost(mesh, origin, n), _outermost(mesh, origin, -n)
    if plus is None or minus is None:
        return None
    if abs(float(plus[1] @ n)) < PARALLEL or abs(float(minus[1] @ n)) < PARALLEL:
        return None
    return (plus[0], minus[0]) if MIN_WIDTH_M <= plus[0] + minus[0] <= stroke else None


class _Fingers:
    """A 2F-85's closed fingers at a grasp of `part` in its assembled pose, against the other parts."""

    def __init__(self, check: FingerClearance, part: Part, design: Design) -> None:
        self.check = check
        self.pose = part.pose.matrix()
        self.others = {p.id: p.pose.matrix() for p in design.parts if p.id != part.id}
        self.tcp = np.eye(4)
        self.tcp[2, 3] = TCP_DEPTH_2F85

    def clash(self, grasp: np.ndarray, width: float, exact: bool = False) -> FingerClash | None:
        """The deepest finger link in another part with the TCP at `grasp` (part frame), or None
        (`exact`: its depth by manifold3d, else FCL's)."""
        flange = self.pose @ grasp @ np.linalg.inv(self.tcp)
        found = self.check.clashes(width, self.tcp, flange, self.others, exact=exact)
        return found[0] if found else None


def write_recipes(report: GraspReport, book: RecipeBook | None, path: Path) -> RecipeBook:
    """`book`'s recipes and the generated ones, written to `path` (atomically)."""
    from planning.cad.write import atomic_write

    out = RecipeBook(recipes=[*(book.recipes if book else []), *report.recipes])
    atomic_write(path, (out.model_dump_json(indent=2, exclude_defaults=False) + "\n").encode())
    return out


def generate_recipes(design: Design, design_file: Path, db: ToolingDatabase, book: RecipeBook | None = None,
                     options: GraspOptions = GraspOptions()) -> GraspReport:
    """Recipes for every part model of `design` that neither `book` nor a gripper's grasp
    list in `db` covers, for each gripper of `db` that fits (one per model and gripper)."""
    report = GraspReport()
    covered = {r.part_model for r in book.recipes} if book else set()
    done: set[str] = set()
    clearance: FingerClearance | None = None
    for part in design.parts:
        model = part.model_name
        if model in covered or model in done:
            continue
        done.add(model)
        reasons = []
        for g in db.grippers:
            if g.grasps.get(model):
                reasons.append(f"{g.model}: the tooling db lists its grasps")
                continue
            if clearance is None and is_2f85(g.model):
                clearance = FingerClearance(design, design_file)
            pose, why = grasp_for(design, design_file, part, g, options, clearance)
            if pose is None:
                reasons.append(f"{g.model}: {why}")
                continue
            report.recipes.append(Recipe(part_model=model, gripper_model=g.model, jig_grasp=pose, assembly_grasp=pose,
                                         approach_distance=options.approach_distance, io=g.io, generated=True))
        if not any(r.part_model == model for r in report.recipes):
            report.skipped[model] = "; ".join(reasons) or "no gripper in the tooling db"
    return report
