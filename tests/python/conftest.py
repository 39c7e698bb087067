"""Shared fixtures: the real meshes of Debian's libcgal-demo and small generated meshes."""

import os
import pathlib

import numpy as np
import pytest

DATA_DIR = pathlib.Path(os.environ.get("MESHMORPH_DATA_DIR",
                                       pathlib.Path(__file__).resolve().parents[2] / ".cache" / "meshes"))


@pytest.fixture(scope="session")
def data_dir():
    # The real meshes are part of the test set: missing data is a failure, not a skip.
    assert DATA_DIR.is_dir() and any(DATA_DIR.glob("*.off")), \
        f"real meshes missing in {DATA_DIR}: run tools/setup.sh"
    return DATA_DIR


def icosphere(level=2):
    """Unit icosphere, outward-oriented, with 10 * 4**level + 2 vertices."""
    t = (1 + 5 ** 0.5) / 2
    vertices = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
                (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
             (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11),
             (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    vertices = [np.array(v, dtype=float) / np.linalg.norm(v) for v in vertices]
    for _ in range(level):
        midpoint = {}

        def middle(a, b):
            key = (min(a, b), max(a, b))
            if key not in midpoint:
                m = vertices[a] + vertices[b]
                vertices.append(m / np.linalg.norm(m))
                midpoint[key] = len(vertices) - 1
            return midpoint[key]

        refined = []
        for a, b, c in faces:
            ab, bc, ca = middle(a, b), middle(b, c), middle(c, a)
            refined += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = refined
    return np.array(vertices), np.array(faces, dtype=np.int32)


def torus(rings=16, sides=8, major=1.0, minor=0.3):
    """Closed genus-1 surface."""
    u, v = np.meshgrid(np.arange(rings), np.arange(sides), indexing="ij")
    a, b = 2 * np.pi * u / rings, 2 * np.pi * v / sides
    vertices = np.stack([(major + minor * np.cos(b)) * np.cos(a), (major + minor * np.cos(b)) * np.sin(a),
                         minor * np.sin(b)], axis=-1).reshape(-1, 3)
    faces = []
    for i in range(rings):
        for j in range(sides):
            p, q = i * sides + j, ((i + 1) % rings) * sides + j
            r, s = ((i + 1) % rings) * sides + (j + 1) % sides, i * sides + (j + 1) % sides
            faces += [(p, q, r), (p, r, s)]
    return vertices, np.array(faces, dtype=np.int32)


def grid_disk(n=8):
    """Triangulated unit square: one boundary loop."""
    u, v = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1), indexing="ij")
    vertices = np.stack([u.ravel(), v.ravel(), np.zeros(u.size)], axis=-1)
    faces = []
    for i in range(n):
        for j in range(n):
            p, q, r, s = i * (n + 1) + j, (i + 1) * (n + 1) + j, (i + 1) * (n + 1) + j + 1, i * (n + 1) + j + 1
            faces += [(p, q, r), (p, r, s)]
    return vertices, np.array(faces, dtype=np.int32)


def canonical_faces(faces):
    """Face set up to order and rotation (orientation kept)."""
    faces = np.asarray(faces)
    rolled = [tuple(np.roll(f, -int(np.argmin(f)))) for f in faces]
    return sorted(rolled)
