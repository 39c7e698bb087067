"""Feature pairs as plain data: the pairs JSON of the design, index checks, and mirroring across X.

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


MirrorResult = namedtuple("MirrorResult", "pairs added skipped")
MirrorResult.__doc__ = """pairs: the input pairs followed by the new mirrored ones; added: indices of the new pairs in
pairs; skipped: (input pair index, reason) for each pair that got no mirror."""


def _extent(vertices):
    return float(np.linalg.norm(vertices.max(axis=0) - vertices.min(axis=0))) if len(vertices) else 0.0


def _nearest(vertices, point):
    distances = np.einsum("ij,ij->i", vertices - point, vertices - point)
    index = int(np.argmin(distances))
    return index, float(np.sqrt(distances[index]))


def _mirror_vertex(vertices, index, tolerance):
    """(mirror vertex index or None, why not). The mirror of vertex index across x = 0 is the nearest vertex to
    its mirrored position, if that lies within tolerance (a mesh that is not symmetric has no mirror)."""
    point = vertices[index] * np.array([-1.0, 1.0, 1.0])
    mirror, distance = _nearest(vertices, point)
    if distance > tolerance:
        return None, f"no vertex within {tolerance:.3g} of the mirrored position of vertex {index} (nearest " \
                     f"{distance:.3g} away): is the mesh symmetric across X?"
    return mirror, ""


def mirror_pairs(pairs, source_vertices, target_vertices, relative_tolerance=0.02, relative_plane=0.01):
    """Adds, for each pair, the pair mirrored across the plane x = 0 of each mesh's coordinates.

    source_vertices, target_vertices: (N, 3) vertex positions in each object's own space (the model's symmetry
    plane is x = 0 there, as Blender's X mirror assumes). A mirrored position snaps to the nearest vertex if one lies
    within relative_tolerance times the mesh's bounding-box diagonal. Skipped, with the reason: pairs on the
    symmetry plane (on either side |x| within relative_plane times the diagonal: a snout picked a vertex off the
    middle must not gain a twin a vertex away, two landmarks that close fold the warp), pairs whose mirror already
    exists or would reuse a paired vertex, and pairs without a symmetric vertex. Returns a MirrorResult; the input
    list is not changed.
    """
    sides = {"source": np.asarray(source_vertices, dtype=np.float64).reshape(-1, 3),
             "target": np.asarray(target_vertices, dtype=np.float64).reshape(-1, 3)}
    check_indices(pairs, len(sides["source"]), len(sides["target"]))
    extent = {side: _extent(vertices) for side, vertices in sides.items()}
    result = [dict(pair) for pair in pairs]
    used = {side: {pair[side] for pair in pairs} for side in sides}
    added, skipped = [], []
    for k, pair in enumerate(pairs):
        mirror, reason = {}, ""
        for side, vertices in sides.items():
            mirror[side], why = _mirror_vertex(vertices, pair[side], relative_tolerance * extent[side])
            reason = reason or (f"{side}: {why}" if why else "")
        on_plane = any(abs(vertices[pair[side], 0]) <= relative_plane * extent[side] or mirror[side] == pair[side]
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
    return MirrorResult(result, added, skipped)
