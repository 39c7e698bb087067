"""meshmorph's Python interface: numpy arrays in, numpy arrays and dicts out.

Importable with plain python3 (no bpy). Shapes and dtypes are checked here, so that a wrong array
raises ValueError before any native work; errors of the library arrive as the exception classes
below, with the library's messages.
"""

from dataclasses import dataclass
from typing import Callable, Optional, Sequence

import numpy as np

from . import _meshmorph as _native

Error = _native.Error
MeshIOError = _native.MeshIOError
InvalidMeshError = _native.InvalidMeshError
CancelledError = _native.CancelledError
InvalidPairsError = _native.InvalidPairsError
Normalization = _native.Normalization

Progress = Callable[[float], Optional[bool]]


@dataclass
class Mesh:
    vertices: np.ndarray  # (N, 3) float64
    faces: np.ndarray  # (M, 3) int32
    notes: list  # what reading changed (triangulated polygons)


@dataclass
class Simplified:
    vertices: np.ndarray  # (n, 3) float64, at their input positions
    faces: np.ndarray  # (m, 3) int32 into vertices
    original_index: np.ndarray  # (n,) input index of each simplified vertex
    collapses: np.ndarray  # (N - n, 4) int32: removed, kept, left, right (-1 on the boundary)
    input_vertices: int
    reached_target: bool


def as_vertices(vertices, name="vertices") -> np.ndarray:
    array = np.asarray(vertices)
    if array.ndim != 2 or array.shape[1] != 3:
        raise ValueError(f"{name} must be an (N, 3) array, not shape {array.shape}")
    if not np.issubdtype(array.dtype, np.number):
        raise ValueError(f"{name} must be numeric, not {array.dtype}")
    return np.ascontiguousarray(array, dtype=np.float64)


def as_faces(faces, name="faces") -> np.ndarray:
    array = np.asarray(faces)
    if array.ndim != 2 or array.shape[1] != 3:
        raise ValueError(f"{name} must be an (M, 3) array of triangles, not shape {array.shape}")
    if array.size and not np.issubdtype(array.dtype, np.integer):
        raise ValueError(f"{name} must hold integer vertex indices, not {array.dtype}")
    if array.size and (array.max() > np.iinfo(np.int32).max or array.min() < np.iinfo(np.int32).min):
        raise ValueError(f"{name} holds indices beyond the 32-bit range")
    return np.ascontiguousarray(array, dtype=np.int32)


def read_mesh(path) -> Mesh:
    """Reads an OFF, OBJ, PLY or STL file; polygons are triangulated (said in notes)."""
    vertices, faces, notes = _native.read_mesh(str(path))
    return Mesh(vertices, faces, list(notes))


def write_mesh(path, vertices, faces) -> None:
    """Writes a triangle mesh; the format follows the extension."""
    _native.write_mesh(str(path), as_vertices(vertices), as_faces(faces))


def info(vertices, faces) -> dict:
    """Validates a mesh: the dict of `meshmorph info --json` (topology 'sphere', 'disk' or
    'unsupported' with 'reasons')."""
    return _native.validate_mesh(as_vertices(vertices), as_faces(faces))


def require_supported(report: dict, name: str) -> None:
    """Raises InvalidMeshError naming `name` when a report from info() is unsupported."""
    if report["topology"] == "unsupported":
        raise InvalidMeshError(f"{name}: unsupported mesh: " + "; ".join(report["reasons"]))


def normalize(vertices) -> Normalization:
    """PCA normalization: principal frame, centred, inside the unit sphere; apply() and invert()."""
    return _native.compute_normalization(as_vertices(vertices))


def simplify(vertices, faces, target_vertices: int, keep: Sequence[int] = (),
             max_normal_deviation_degrees: float = 90.0, progress: Optional[Progress] = None) -> Simplified:
    """Quadric simplification by edge collapses that keeps the topology and the `keep` vertices.

    progress(fraction) is called now and then from the worker; returning False cancels
    (CancelledError). The GIL is released while the native code runs.
    """
    if int(target_vertices) < 4:
        raise ValueError("target_vertices must be at least 4")
    keep = [int(k) for k in keep]
    result = _native.simplify(as_vertices(vertices), as_faces(faces), int(target_vertices), keep,
                              float(max_normal_deviation_degrees), progress)
    return Simplified(result["vertices"], result["faces"], np.asarray(result["original_index"], dtype=np.int32),
                      result["collapses"], int(result["input_vertices"]), bool(result["reached_target"]))


def replay_vertex_splits(simplified: Simplified, count: int = -1) -> np.ndarray:
    """Faces after undoing the newest `count` collapses (all by default), in input vertex indices."""
    return _native.replay_vertex_splits(as_faces(simplified.faces), simplified.original_index.tolist(),
                                        np.ascontiguousarray(simplified.collapses, dtype=np.int32),
                                        simplified.input_vertices, int(count))


DISK_METHODS = ("elrp", "tutte", "mvc", "harmonic")
PARAM_METHODS = ("default", "elrp", "tutte", "mvc", "harmonic", "curvature", "alexa")


def parameterize(vertices, faces, method: str = "default"):
    """Maps a mesh onto its domain and measures the map, as `meshmorph param` does.

    Returns (P, report): P is (N, 3), (u, v, 0) on the unit disk or points on the unit sphere, in the
    input's vertex order; report holds method, domain, flips, distortion, seconds and, for spheres,
    the route taken. 'default' is ELRP for disk-like meshes and curvature for closed ones. Baselines
    that fold (harmonic, alexa) come back with report['valid'] False.
    """
    if method not in PARAM_METHODS:
        raise ValueError(f"unknown parameterization method {method!r}; choose one of {', '.join(PARAM_METHODS)}")
    return _native.parameterize(as_vertices(vertices), as_faces(faces), method)



def map_to_disk(vertices, faces, method: str = "elrp") -> dict:
    """Maps a disk-like mesh onto the unit disk: {'uv': (N, 2), 'boundary': loop, 'flipped_faces',
    'degenerate_faces'}. ELRP, Tutte and mean value never fold (convex combinations); harmonic can."""
    if method not in DISK_METHODS:
        raise ValueError(f"unknown disk map method {method!r}; choose one of {', '.join(DISK_METHODS)}")
    return _native.map_to_disk(as_vertices(vertices), as_faces(faces), method)


SPHERE_METHODS = ("curvature", "alexa")


def map_to_sphere(vertices, faces, method: str = "curvature", coarse_vertices: int = 1000,
                  allow_folds: bool = False) -> dict:
    """Maps a closed genus-0 mesh onto the unit sphere: {'S': (N, 3), 'valid', 'flipped_faces',
    'degenerate_faces', 'total_signed_area', 'route', 'seconds', ...}. Raises Error when no valid map
    is found, unless allow_folds (for comparing baselines)."""
    if method not in SPHERE_METHODS:
        raise ValueError(f"unknown sphere map method {method!r}; choose one of {', '.join(SPHERE_METHODS)}")
    return _native.map_to_sphere(as_vertices(vertices), as_faces(faces), method, int(coarse_vertices),
                                 bool(allow_folds))


def as_pairs(pairs) -> list:
    """Feature pairs as (source, target, name) tuples, from dicts of the pairs JSON
    ({'source': 12, 'target': 340, 'name': 'nose'}) or from (source, target[, name]) sequences."""
    out = []
    for k, pair in enumerate(pairs):
        if isinstance(pair, dict):
            source, target, name = pair.get("source"), pair.get("target"), pair.get("name", "")
        else:
            source, target, name = (list(pair) + [""])[:3]
        if isinstance(source, bool) or isinstance(target, bool) or not isinstance(source, (int, np.integer)) \
                or not isinstance(target, (int, np.integer)):
            raise ValueError(f"pair {k}: source and target must be vertex indices, not {source!r} and {target!r}")
        out.append((int(source), int(target), str(name or "")))
    return out


def align_features(source_map, source_faces, target_map, target_faces, pairs, domain: str = "sphere",
                   basis: str = "ctps-c2a", support_radius: float = 2.0, steps: int = 15,
                   meet_at_midpoint: bool = True) -> dict:
    """Warps both maps (from parameterize) so each feature pair meets, without a fold.

    Returns {'source', 'target': warped (N, 3) maps, 'landmark_gap', 'source_warp', 'target_warp':
    steps, halvings, fss_min, fss_mean, dis_percent, largest_travel, seconds}. Raises InvalidPairsError naming the pairs that
    cannot be used or aligned.
    """
    return _native.align_features(as_vertices(source_map, "source_map"), as_faces(source_faces),
                                  as_vertices(target_map, "target_map"), as_faces(target_faces), domain,
                                  as_pairs(pairs), basis, float(support_radius), int(steps), bool(meet_at_midpoint))


def pseudo_metamesh(source_vertices, source_faces, source_map, target_vertices, target_faces, target_map,
                    domain: str = "sphere", max_depth: int = 8, max_error_percent: float = 0.45) -> dict:
    """The pseudo-metamesh of two aligned maps (thesis §VI.3): {'faces', 'param', 'source' (t = 0),
    'target' (t = 1), 'max_depth', 'crowded_faces', 'error_splits', 'coarse_faces', 'red_splits',
    'green_splits'}. Faces farther than max_error_percent (of the source's diagonal) from the source
    surface at t = 0 are split further; 0 leaves the thesis's construction."""
    return _native.build_pseudo_metamesh(as_vertices(source_vertices), as_faces(source_faces),
                                         as_vertices(source_map, "source_map"), as_vertices(target_vertices),
                                         as_faces(target_faces), as_vertices(target_map, "target_map"), domain,
                                         int(max_depth), float(max_error_percent))


MORPH_METHODS = ("thesis", "common")
REPAIR_LEVELS = ("none", "safe", "fill-holes")
HOLE_FILLING = ("all", "all-but-largest")


def repair_mesh(vertices, faces, level: str = "safe", holes: str = "all") -> dict:
    """Repairs a mesh as morph() does before validating it.

    level: 'safe' (weld seam duplicates, collapse zero-area and needle faces, split non-manifold
    vertices, keep the largest piece, orient consistently and outward), 'fill-holes' (the same and fill
    holes with CGAL's refine-and-fair: holes='all' makes it closed, 'all-but-largest' disk-like) or
    'none'. Returns {'vertices', 'faces', 'input_vertex' (per output vertex its input vertex, -1 for a
    fill vertex), 'output_vertex' (per input vertex its output vertex, -1 when left out), 'filled' (per
    output face), 'changed', 'report' (counts, and 'notes': one sentence per change)}.
    """
    if level not in REPAIR_LEVELS:
        raise ValueError(f"unknown repair level {level!r}; choose one of {', '.join(REPAIR_LEVELS)}")
    if holes not in HOLE_FILLING:
        raise ValueError(f"unknown hole filling {holes!r}; choose one of {', '.join(HOLE_FILLING)}")
    return _native.repair_mesh(as_vertices(vertices), as_faces(faces), level, holes)


def morph(source_vertices, source_faces, target_vertices, target_faces, pairs, basis: str = "ctps-c2a",
          support_radius: float = 2.0, steps: int = 15, max_error_percent: float = 0.45, stages: bool = False,
          progress=None, method: str = "common", tolerance_percent: float = 0.25, repair: str = "safe") -> dict:
    """The whole morph of two meshes of one kind (both closed genus 0, or both disk-like).

    pairs: the pairs JSON's list, or (source, target[, name]) tuples. progress(fraction, stage) is
    called between stages; returning False cancels (CancelledError). The GIL is released meanwhile.
    Returns {'faces': (M, 3), 'source': (N, 3) at t = 0 in the source's coordinates, 'target': (N, 3)
    at t = 1 in the target's, 'on_source', 'on_target': where each vertex lies on each input as
    {'face': (N,) int32 into the faces given, 'bary': (N, 3)} (for transfer_corners), 'report': dict};
    the shape at t is (1 - t) * source + t * target.
    max_error_percent: the metamesh's tolerance to the source at t = 0, in % of its diagonal (0: the
    thesis's construction alone). With stages=True the result also has 'stages': {name: {'vertices',
    'faces'[, 'original_index']}} for 'source_simplified' (sphere only; original_index: the input
    index of each vertex), 'source_map', 'source_aligned' (input vertex order) and the same for target.
    method: 'common' (the default: one common triangulation, fold-free in both domains, within
    tolerance_percent of both inputs; its stages are the maps and 'common_source_domain',
    'common_target_domain') or 'thesis' (the RBF warp and pseudo-metamesh above). basis, support_radius, steps and
    max_error_percent are the thesis method's, tolerance_percent the common one's.
    repair: how each input is repaired first (see repair_mesh): 'safe' (default: weld seam duplicates,
    collapse zero-area faces, split non-manifold vertices, keep the largest piece, orient outward),
    'fill-holes' (also fill holes: all of them when either mesh is closed, else all but the longest),
    'none'. Pairs stay in the inputs' numbering. What was done is in report['notes'] ({'source': [...],
    'target': [...]}) and report['repair']; faces lying in filled holes at both ends are dropped.
    """
    if repair not in REPAIR_LEVELS:
        raise ValueError(f"unknown repair level {repair!r}; choose one of {', '.join(REPAIR_LEVELS)}")
    if method not in MORPH_METHODS:
        raise ValueError(f"unknown morph method {method!r}; choose one of {', '.join(MORPH_METHODS)}")
    if not (0.01 <= float(tolerance_percent) <= 100):
        raise ValueError(f"tolerance_percent must be from 0.01 to 100, not {tolerance_percent}")
    return _native.morph(as_vertices(source_vertices, "source_vertices"), as_faces(source_faces, "source_faces"),
                         as_vertices(target_vertices, "target_vertices"), as_faces(target_faces, "target_faces"),
                         as_pairs(pairs), basis, float(support_radius), int(steps), float(max_error_percent),
                         bool(stages), progress, method, float(tolerance_percent), repair)


def transfer_corners(vertices, faces, values, metamesh_faces, on, tolerance: float = 1e-6) -> dict:
    """Carries an input's per-corner attribute onto the metamesh (morph()'s 'faces' and 'on_source' or
    'on_target').

    values: (3 M_in, k) or (M_in, 3, k), row 3 f + j for corner j of input face f (UVs: k = 2, colours:
    k = 4). Returns {'values': (3 M, k) per metamesh corner, 'reference_face': (M,) the input face whose
    chart each metamesh face's corners are in, 'charts': how many charts the input has (faces joined
    where the values agree within tolerance), 'straddling_faces': metamesh faces over a chart's edge}.
    A metamesh face over a UV seam takes all three corners from one chart, never one stretched across
    the atlas.
    """
    faces = as_faces(faces)
    array = np.asarray(values, dtype=np.float64)
    if array.ndim == 3:
        array = array.reshape(-1, array.shape[2])
    if array.ndim != 2 or array.shape[0] != 3 * len(faces) or array.shape[1] < 1:
        raise ValueError(f"values must be (3 * {len(faces)}, k) per face corner, not shape {np.shape(values)}")
    if not np.isfinite(array).all():
        raise ValueError("values must be finite")
    face = np.ascontiguousarray(np.asarray(on["face"]), dtype=np.int32)
    bary = as_vertices(on["bary"], "on['bary']")
    if face.ndim != 1 or len(face) != len(bary):
        raise ValueError(f"on['face'] must be one index per point ({len(bary)}), not shape {face.shape}")
    return _native.transfer_corners(as_vertices(vertices), faces, np.ascontiguousarray(array),
                                    as_faces(metamesh_faces, "metamesh_faces"), face, bary, float(tolerance))


INTERPOLATION_METHODS = ("arap", "linear")


def interpolate(faces, source, target, ts, method: str = "arap", rotation_hint=None,
                progress: Optional[Progress] = None, rotation_smoothing: Optional[float] = None) -> list:
    """In-betweens of one mesh in two shapes (e.g. morph()'s 'source' and 'target' with its 'faces').

    Returns one (N, 3) array per t of ts: exactly source at t = 0 and target at t = 1. 'linear' is
    (1 - t) * source + t * target, which shrinks turning parts; 'arap' interpolates each face's rotation
    and stretch and fits the vertices to them (one factorization, then one solve per t, with the GIL
    released), keeping the centroid on the linear blend. rotation_hint (axis * radians) picks the turn
    for a rigid rotation the two ends cannot tell apart (270 degrees from -90; by default the shorter); progress(fraction) is
    called during the factorization, and returning False cancels (CancelledError). rotation_smoothing
    is the length, as a fraction of the source's diagonal, over which the faces' rotations are smoothed
    before they are interpolated (the library's default, a tenth, when None; 0 takes each face's own).
    """
    if method not in INTERPOLATION_METHODS:
        raise ValueError(f"unknown interpolation method {method!r}; choose one of {', '.join(INTERPOLATION_METHODS)}")
    faces = as_faces(faces)
    source = as_vertices(source, "source")
    target = as_vertices(target, "target")
    if source.shape != target.shape:
        raise ValueError(f"source and target must have the same shape, not {source.shape} and {target.shape}")
    if faces.size and (faces.min() < 0 or faces.max() >= len(source)):
        raise ValueError(f"faces refer to vertices outside 0..{len(source) - 1}")
    ts = [float(t) for t in np.atleast_1d(np.asarray(ts, dtype=np.float64))]
    hint = None if rotation_hint is None else np.asarray(rotation_hint, dtype=np.float64)
    if hint is not None and hint.shape != (3,):
        raise ValueError(f"rotation_hint must be 3 numbers (axis * angle), not shape {hint.shape}")
    if rotation_smoothing is not None and not (np.isfinite(rotation_smoothing) and rotation_smoothing >= 0):
        raise ValueError(f"rotation_smoothing must be a finite length of 0 or more, not {rotation_smoothing!r}")
    if method == "linear":
        return [source.copy() if t == 0 else target.copy() if t == 1 else (1 - t) * source + t * target for t in ts]
    options = {} if rotation_smoothing is None else {"rotation_smoothing": float(rotation_smoothing)}
    if hint is not None:
        options["rotation_hint"] = hint
    interpolator = _native.ArapInterpolator(faces, source, target, progress=progress, **options)
    return [interpolator.at(t) for t in ts]


def signed_volume(vertices, faces) -> float:
    """The volume a closed, outward-oriented mesh encloses (negative when its faces point inward)."""
    return _native.signed_volume(as_vertices(vertices), as_faces(faces))
