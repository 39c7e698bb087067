"""api.interpolate: ends exact, a rigid turn stays rigid under 'arap' while 'linear' shrinks, a closed
mesh's volume follows the blend of its end volumes (the native keep_blended_volume, on by default), bad
input raises ValueError before any native work, cancel raises CancelledError."""

import numpy as np
import pytest

from conftest import grid_disk, icosphere
from meshmorph import _meshmorph, api


def rotation_z(degrees):
    a = np.radians(degrees)
    return np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])


def stretched_sphere():
    V, F = icosphere(3)
    return V * [2.0, 0.5, 0.5], F


def test_ends_are_exact_for_both_methods():
    V, F = stretched_sphere()
    target = V @ rotation_z(120).T + [1, 2, 3]
    for method in ("arap", "linear"):
        frames = api.interpolate(F, V, target, [0, 0.5, 1], method=method)
        assert len(frames) == 3 and all(f.shape == V.shape for f in frames)
        assert np.array_equal(frames[0], V) and np.array_equal(frames[2], target)


def test_rigid_turn_stays_rigid_and_keeps_volume():
    V, F = stretched_sphere()
    target = V @ rotation_z(90).T
    arap, linear = (api.interpolate(F, V, target, [0.5], method=m)[0] for m in ("arap", "linear"))
    diagonal = np.linalg.norm(V.max(0) - V.min(0))
    assert np.abs(arap - V @ rotation_z(45).T).max() < 1e-6 * diagonal
    volume = api.signed_volume(V, F)
    assert api.signed_volume(arap, F) == pytest.approx(volume, rel=1e-3)
    assert api.signed_volume(linear, F) < 0.75 * volume


def test_rotation_hint_takes_the_long_way_round():
    V, F = stretched_sphere()
    target = V @ rotation_z(270).T
    frame = api.interpolate(F, V, target, [0.5], rotation_hint=(0, 0, np.radians(270)))[0]
    diagonal = np.linalg.norm(V.max(0) - V.min(0))
    assert np.abs(frame - V @ rotation_z(135).T).max() < 1e-6 * diagonal


def test_volume_follows_the_blend_of_the_end_volumes():
    V, F = icosphere(3)
    target = 2.0 * V  # the face-wise fit alone gives the sphere scaled by 1.5: (1.5 ** 3) / 4.5 = 75 %
    volume = api.signed_volume(V, F)
    frame = api.interpolate(F, V, target, [0.5])[0]
    assert api.signed_volume(frame, F) == pytest.approx(4.5 * volume, rel=1e-9)
    unscaled = _meshmorph.ArapInterpolator(F, V, target, keep_blended_volume=False).at(0.5)
    assert api.signed_volume(unscaled, F) == pytest.approx(1.5 ** 3 * volume, rel=1e-6)
    # The positional form api.interpolate uses with a hint still works, with the volume kept.
    positional = _meshmorph.ArapInterpolator(F, V, target, np.zeros(3), None).at(0.5)
    assert np.array_equal(positional, frame)


def test_disk_gives_finite_frames():
    V, F = grid_disk(8)
    target = V.copy()
    target[:, 2] = np.sin(np.pi * V[:, 0])
    frames = api.interpolate(F, V, target, np.linspace(0, 1, 5))
    assert all(np.isfinite(f).all() for f in frames)


def test_rotation_smoothing_reaches_the_library():
    # A rough sphere turned: each face's own rotation (0) scatters, the smoothed field follows the turn.
    V, F = icosphere(3)
    rough = V * (1 + 0.02 * np.random.default_rng(7).uniform(-1, 1, (len(V), 1)))
    target = rough @ rotation_z(120).T
    wanted = (0.5 * (V + rough)) @ rotation_z(60).T
    smoothed = api.interpolate(F, V, target, [0.5])[0]
    own = api.interpolate(F, V, target, [0.5], rotation_smoothing=0)[0]
    assert np.abs(smoothed - wanted).max() < 0.5 * np.abs(own - wanted).max()
    assert np.array_equal(api.interpolate(F, V, target, [0.5], rotation_smoothing=0.1)[0], smoothed)


@pytest.mark.parametrize("smoothing", [-0.1, float("nan"), float("inf")])
def test_bad_rotation_smoothing_raises_value_error(smoothing):
    V, F = icosphere(2)
    with pytest.raises(ValueError, match="rotation_smoothing"):
        api.interpolate(F, V, 2 * V, [0.5], rotation_smoothing=smoothing)


@pytest.mark.parametrize("faces, source, target, ts, method, word", [
    (np.zeros((2, 4), dtype=np.int32), np.zeros((3, 3)), np.zeros((3, 3)), [0.5], "arap", "triangles"),
    (np.array([[0, 1, 2]]), np.zeros((3, 3)), np.zeros((4, 3)), [0.5], "arap", "same shape"),
    (np.array([[0, 1, 3]]), np.zeros((3, 3)), np.zeros((3, 3)), [0.5], "arap", "outside"),
    (np.array([[0, 1, 2]]), np.zeros((3, 3)), np.zeros((3, 3)), [0.5], "spline", "unknown interpolation"),
])
def test_bad_input_raises_value_error(faces, source, target, ts, method, word):
    with pytest.raises(ValueError, match=word):
        api.interpolate(faces, source, target, ts, method=method)


def test_cancel_raises_cancelled_error():
    V, F = icosphere(2)
    with pytest.raises(api.CancelledError):
        api.interpolate(F, V, 2 * V, [0.5], progress=lambda fraction: False)
