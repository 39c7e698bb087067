"""Feature pairs as plain data: the pairs JSON of the design, index checks, and mirroring across X, Y or Z, the
axis chosen or found from the mesh's symmetry.

No bpy here, so that pytest covers it with the system Python and the operators stay thin. A pair is
a dict {"source": int, "target": int, "name": str}, the shape of the pairs file and of what
meshmorph.api.morph accepts.
"""

import json
import re
from collections import namedtuple

import numpy as np


class PairsError(ValueError):
    """A pairs file or list that cannot be used; the message names the file, the pair and the problem."""


def _pair_label(k, pair):
    # Pairs are counted from 1 in messages, as the panel's list shows them.
    name = pair.get("name") if isinstance(pair, dict) else None
    return f"pair {k + 1} ({name!r})" if name else f"pair {k + 1}"


def _is_index(value):
    # JSON true/false would pass isinstance(value, int); a vertex index is never a boolean.
    return isinstance(value, int) and not isinstance(value, bool) and value >= 0


def parse_pairs(data, origin="pairs"):
    """The validated pair list of a decoded pairs JSON document. origin prefixes error messages."""
    if not isinstance(data, dict) or not isinstance(data.get("pairs"), list):
        raise PairsError(f'{origin}: expected {{"pairs": [{{"source": i, "target": j, "name": "..."}}, ...]}}')
    pairs = []
    for k, entry in enumerate(data["pairs"]):
        if not isinstance(entry, dict):
            raise PairsError(f"{origin}: pair {k + 1}: expected an object with source, target and name")
        label = _pair_label(k, entry)
        for side in ("source", "target"):
            if side not in entry:
                raise PairsError(f'{origin}: {label}: "{side}" vertex index is missing')
            if not _is_index(entry[side]):
                raise PairsError(f'{origin}: {label}: "{side}" must be a vertex index (an integer >= 0), '
                                 f"not {entry[side]!r}")
        name = entry.get("name", "")
        if not isinstance(name, str):
            raise PairsError(f'{origin}: {label}: "name" must be a string, not {name!r}')
        pairs.append({"source": entry["source"], "target": entry["target"], "name": name})
    check_unique(pairs, origin)
    return pairs


def check_unique(pairs, origin="pairs"):
    """Each vertex may mark one feature only: the library refuses a vertex used by two pairs."""
    for side in ("source", "target"):
        first_use = {}
        for k, pair in enumerate(pairs):
            earlier = first_use.setdefault(pair[side], k)
            if earlier != k:
                raise PairsError(f"{origin}: {_pair_label(earlier, pairs[earlier])} and {_pair_label(k, pair)} "
                                 f"use the same {side} vertex {pair[side]}")


def check_indices(pairs, source_count, target_count, source_name="source", target_name="target"):
    """Raises PairsError for the first pair whose vertex does not exist on its mesh."""
    for k, pair in enumerate(pairs):
        for side, count, owner in (("source", source_count, source_name), ("target", target_count, target_name)):
            if pair[side] >= count:
                raise PairsError(f"{_pair_label(k, pair)}: {side} vertex {pair[side]} does not exist on "
                                 f"{owner!r} (it has {count} vertices)")


def read_pairs(path):
    """The pairs of a pairs JSON file. Raises PairsError naming the file and the problem."""
    try:
        with open(path, encoding="utf-8") as stream:
            data = json.load(stream)
    except OSError as error:
        raise PairsError(f"{path}: cannot read the pairs file ({error.strerror or error})") from error
    except UnicodeDecodeError as error:
        raise PairsError(f"{path}: not a text file ({error.reason})") from error
    except json.JSONDecodeError as error:
        raise PairsError(f"{path}: not valid JSON (line {error.lineno}, column {error.colno}: {error.msg})") from error
    return parse_pairs(data, str(path))


def format_pairs(pairs, source_name=None, target_name=None):
    """The pairs JSON text: one pair per line, so that a diff of two versions shows the changed pairs."""
    head = {}
    if source_name is not None:
        head["source"] = source_name
    if target_name is not None:
        head["target"] = target_name
    lines = ["{"] + [f"  {json.dumps(key)}: {json.dumps(value)}," for key, value in head.items()]
    entries = [json.dumps({"source": int(p["source"]), "target": int(p["target"]), "name": p.get("name", "")})
               for p in pairs]
    if entries:
        lines.append('  "pairs": [')
        lines += [f"    {entry}," for entry in entries[:-1]] + [f"    {entries[-1]}", "  ]"]
    else:
        lines.append('  "pairs": []')
    return "\n".join(lines + ["}"]) + "\n"


def write_pairs(path, pairs, source_name=None, target_name=None):
    """Writes the pairs file; source_name and target_name are informative and ignored when read back."""
    text = format_pairs(pairs, source_name, target_name)
    try:
        with open(path, "w", encoding="utf-8") as stream:
            stream.write(text)
    except OSError as error:
        raise PairsError(f"{path}: cannot write the pairs file ({error.strerror or error})") from error


# --- Mirroring ---------------------------------------------------------------------------------------------------

# Side words swap in the case they are written in, as whole words or camelCase parts ("handLeft"); single-letter
# sides only next to a separator, so that "Lip" or "R2" stay as they are.
_SIDE_WORDS = {"left": "right", "right": "left"}
_WORD = re.compile(r"((?<![A-Za-z])(?i:left|right)|(?<=[a-z])(?:Left|Right|LEFT|RIGHT))(?![a-z])")
_SUFFIX = re.compile(r"(?<=[._\- ])([LlRr])$")
_PREFIX = re.compile(r"^([LlRr])(?=[._\-])")


def _swap_case_like(word, replacement):
    if word.isupper():
        return replacement.upper()
    if word[0].isupper():
        return replacement.capitalize()
    return replacement


def _swap_letter(letter):
    return {"L": "R", "R": "L", "l": "r", "r": "l"}[letter]


def mirror_name(name, fallback="pair"):
    """The name of the mirrored pair: Left/Right or .L/.R swapped, else a " (mirror)" suffix."""
    swapped, count = _WORD.subn(lambda m: _swap_case_like(m.group(1), _SIDE_WORDS[m.group(1).lower()]), name)
    if count:
        return swapped
    for pattern in (_SUFFIX, _PREFIX):
        swapped, count = pattern.subn(lambda m: _swap_letter(m.group(1)), name)
        if count:
            return swapped
    return f"{name or fallback} (mirror)"


MirrorResult = namedtuple("MirrorResult", "pairs added skipped planes")
MirrorResult.__doc__ = """pairs: the input pairs followed by the new mirrored ones; added: indices of the new pairs in
pairs; skipped: (input pair index, reason) for each pair that got no mirror; planes: {"source": SymmetryPlane,
"target": SymmetryPlane}, the plane each mesh was mirrored across."""

AXES = "XYZ"
MIRROR_AXES = ("X", "Y", "Z", "AUTO")

SymmetryPlane = namedtuple("SymmetryPlane", "axis offset score")
SymmetryPlane.__doc__ = """The plane coordinate[axis] = offset (axis 0, 1, 2 for X, Y, Z) in the mesh's own coordinates;
score: the fraction of the vertices (a sample of them on large meshes) whose reflection across it has a vertex
within the tolerance."""


def describe_plane(plane):
    """"Y" for the plane through the origin, else "X = 1.44" (a plane through the bounding-box centre)."""
    axis = AXES[plane.axis]
    return axis if plane.offset == 0.0 else f"{axis} = {plane.offset:.3g}"


def _extent(vertices):
    return float(np.linalg.norm(vertices.max(axis=0) - vertices.min(axis=0))) if len(vertices) else 0.0


def _nearest_distances(vertices, points):
    """Distance from each point to its nearest vertex; brute force by blocks, as a matrix product, since the add-on
    has no spatial index and the points are few (a sample or the pairs). Blocks of about 4 million distances
    (32 MB) whatever the mesh's size."""
    chunk = max(1, 4_000_000 // max(len(vertices), 1))
    squared = np.einsum("ij,ij->i", vertices, vertices)
    out = np.empty(len(points))
    for begin in range(0, len(points), chunk):
        block = points[begin:begin + chunk]
        # |p - v|^2 = |p|^2 - 2 p.v + |v|^2; |p|^2 is the same along a row, so added after the minimum.
        least = (squared[None, :] - 2.0 * block @ vertices.T).min(axis=1) + np.einsum("ij,ij->i", block, block)
        out[begin:begin + chunk] = np.sqrt(np.maximum(least, 0.0))
    return out


def _reflect(points, plane):
    reflected = np.array(points, dtype=np.float64, copy=True)
    reflected[..., plane.axis] = 2.0 * plane.offset - reflected[..., plane.axis]
    return reflected


def symmetry_score(vertices, axis, offset, tolerance, samples=256):
    """The fraction of vertices (evenly spaced in index order, at most samples of them) whose reflection across
    coordinate[axis] = offset lies within tolerance of a vertex."""
    vertices = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
    if not len(vertices):
        return 0.0
    picked = vertices[np.unique(np.linspace(0, len(vertices) - 1, min(samples, len(vertices))).astype(int))]
    distances = _nearest_distances(vertices, _reflect(picked, SymmetryPlane(axis, offset, 0.0)))
    return float(np.mean(distances <= tolerance))


def symmetry_plane(vertices, axis=None, relative_tolerance=0.02):
    """The axis-aligned plane across which the mesh is most symmetric: for each axis (only the given one, 0-2, if
    axis is not None) the plane through the origin of the mesh's coordinates and the one through its bounding-box
    centre, scored by symmetry_score with relative_tolerance times the bounding-box diagonal. On a tie the
    origin's plane wins, then the lower axis."""
    vertices = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
    tolerance = relative_tolerance * _extent(vertices)
    centre = 0.5 * (vertices.min(axis=0) + vertices.max(axis=0)) if len(vertices) else np.zeros(3)
    best = None
    for a in range(3) if axis is None else (axis,):
        for offset in dict.fromkeys((0.0, float(centre[a]))):
            score = symmetry_score(vertices, a, offset, tolerance)
            if best is None or score > best.score + 1e-9:
                best = SymmetryPlane(a, offset, score)
    return best


def _mirror_vertex(vertices, index, plane, tolerance):
    """(mirror vertex index or None, why not). The mirror of vertex index is the nearest vertex to its reflection
    across the plane, if that lies within tolerance (a mesh that is not symmetric there has no mirror)."""
    point = _reflect(vertices[index], plane)
    distances = np.einsum("ij,ij->i", vertices - point, vertices - point)
    mirror = int(np.argmin(distances))
    distance = float(np.sqrt(distances[mirror]))
    if distance > tolerance:
        return None, f"no vertex within {tolerance:.3g} of the mirrored position of vertex {index} (nearest " \
                     f"{distance:.3g} away): is the mesh symmetric across {AXES[plane.axis]}?"
    return mirror, ""


def _choose_planes(sides, names, axis, relative_tolerance, min_score):
    """Each mesh's plane for the axis choice; PairsError naming the meshes that are not symmetric enough."""
    if axis not in MIRROR_AXES:
        raise PairsError(f"mirror axis {axis!r}: expected one of {', '.join(MIRROR_AXES)}")
    fixed = None if axis == "AUTO" else AXES.index(axis)
    planes = {side: symmetry_plane(vertices, fixed, relative_tolerance) for side, vertices in sides.items()}
    poor = [side for side, plane in planes.items() if plane.score < min_score]
    if not poor:
        return planes
    if fixed is None:
        details = "; ".join(f"{names[side]!r}: at best {planes[side].score:.0%} of its vertices have a mirror image "
                            f"(across {describe_plane(planes[side])})" for side in poor)
        subject = "neither mesh is" if len(poor) == 2 else f"{names[poor[0]]!r} is not"
        raise PairsError(f"{subject} symmetric across X, Y or Z ({details}, {min_score:.0%} needed): "
                         "nothing to mirror")
    side = poor[0]
    best = symmetry_plane(sides[side], None, relative_tolerance)
    hint = f"; it is across {AXES[best.axis]} ({best.score:.0%}): choose {AXES[best.axis]} or Auto" \
        if best.score >= min_score else "; it is not symmetric across any axis"
    raise PairsError(f"{names[side]!r} is not symmetric across {axis}: {planes[side].score:.0%} of its vertices "
                     f"have a mirror image, {min_score:.0%} needed{hint}")


def mirror_pairs(pairs, source_vertices, target_vertices, axis="AUTO", relative_tolerance=0.02, relative_plane=0.01,
                 source_name="source", target_name="target", min_score=0.8):
    """Adds, for each pair, the pair mirrored across each mesh's symmetry plane.

    source_vertices, target_vertices: (N, 3) vertex positions in each object's own space. axis "X", "Y" or "Z":
    both meshes are mirrored across that axis (the plane through the origin or the bounding-box centre, whichever
    is more symmetric); "AUTO": each mesh across its own most symmetric plane (symmetry_plane), so a source
    symmetric across Y and a target symmetric across X both mirror. A mesh whose plane scores below min_score is
    a PairsError that names it. A mirrored position snaps to the nearest vertex if one lies within
    relative_tolerance times the mesh's bounding-box diagonal. Skipped, with the reason: pairs on the symmetry
    plane (on either side within relative_plane times the diagonal of it: a snout picked a vertex off the middle
    must not gain a twin a vertex away, two landmarks that close fold the warp), pairs whose mirror already exists
    or would reuse a paired vertex, and pairs without a symmetric vertex. Returns a MirrorResult; the input list is
    not changed.
    """
    sides = {"source": np.asarray(source_vertices, dtype=np.float64).reshape(-1, 3),
             "target": np.asarray(target_vertices, dtype=np.float64).reshape(-1, 3)}
    names = {"source": source_name, "target": target_name}
    check_indices(pairs, len(sides["source"]), len(sides["target"]), source_name, target_name)
    planes = _choose_planes(sides, names, axis, relative_tolerance, min_score)
    extent = {side: _extent(vertices) for side, vertices in sides.items()}
    result = [dict(pair) for pair in pairs]
    used = {side: {pair[side] for pair in pairs} for side in sides}
    added, skipped = [], []
    for k, pair in enumerate(pairs):
        mirror, reason = {}, ""
        for side, vertices in sides.items():
            mirror[side], why = _mirror_vertex(vertices, pair[side], planes[side], relative_tolerance * extent[side])
            reason = reason or (f"{side}: {why}" if why else "")
        on_plane = any(abs(vertices[pair[side], planes[side].axis] - planes[side].offset)
                       <= relative_plane * extent[side] or mirror[side] == pair[side]
                       for side, vertices in sides.items())
        if on_plane:
            skipped.append((k, "on the symmetry plane"))
        elif reason:
            skipped.append((k, reason))
        elif mirror["source"] in used["source"] or mirror["target"] in used["target"]:
            skipped.append((k, "its mirror is already paired"))
        else:
            result.append({"source": mirror["source"], "target": mirror["target"],
                           "name": mirror_name(pair.get("name", ""), fallback=f"pair {k + 1}")})
            added.append(len(result) - 1)
            used["source"].add(mirror["source"])
            used["target"].add(mirror["target"])
    return MirrorResult(result, added, skipped, planes)
