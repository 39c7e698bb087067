"""The morph's shape keys on the result: Basis (t = 0), K in-betweens and Target (t = 1), chained so that
the one 0-1 "morph" control plays the path through them, and the same key values keyed as an action.

With n = K + 1 steps, key i (1..n, the last one is Target) holds the shape at t_i = i / n. Each key is
blended in and out over its own interval of the control by a hat function: its weight is 1 at t_i and
falls to 0 at t_(i-1) and t_(i+1), so between two neighbouring keys the mix is the straight line from
one to the next, and the control walks the non-linear (ARAP) path key by key. Target rises over the
last interval and stays at 1.

Why both drivers and an action on the same values:
- The drivers ("max(0, 1 - abs(morph * n - i))", "min(1, max(0, morph * n - (n - 1)))") are simple
  expressions, which Blender evaluates without Python: the .blend plays and renders without the add-on
  and with Python auto-run off, and moving the control (or retiming its keys) moves the shape.
- Exporters do not see drivers. Blender's glTF exporter exports a mesh's shape-key drivers only when
  they are driven by a bone of the armature the mesh is skinned to, and otherwise samples the fcurves
  of the shape keys' action (in 3.4 by FCurve.evaluate, not by the driven values). So every key's value
  is also keyed, once per frame of the bake, with linear interpolation: the weights the drivers give at
  each frame, from the control's own fcurve.
- A driver overrides the fcurve of its property, so in Blender the drivers play and the action is what
  the exporter reads; at the bake's frames the two agree. Retiming the "morph" control changes playback
  in Blender but not the action: the Bake panel's "Update Export Keys" (rekey()) samples it again.
"""

import numpy as np

CONTROL = "morph"


def step_count(in_betweens):
    return int(in_betweens) + 1


def key_times(in_betweens):
    """t of each key after Basis: the in-betweens, then Target (1)."""
    n = step_count(in_betweens)
    return [i / n for i in range(1, n + 1)]


def expression(index, in_betweens):
    """The simple-expression driver of key `index` (1..n, n = Target) in terms of the control."""
    n = step_count(in_betweens)
    scaled = CONTROL if n == 1 else f"{CONTROL} * {n}"
    if index == n:
        return f"min(1, max(0, {scaled} - {n - 1}))" if n > 1 else f"min(1, max(0, {CONTROL}))"
    return f"max(0, 1 - abs({scaled} - {index}))"


def weights(morph, in_betweens):
    """The values expression() gives, for an array of control values: (len(morph), n)."""
    n = step_count(in_betweens)
    scaled = np.asarray(morph, dtype=np.float64)[:, None] * n
    index = np.arange(1, n + 1)[None, :]
    result = np.maximum(0.0, 1.0 - np.abs(scaled - index))
    result[:, -1] = np.clip(scaled[:, 0] - (n - 1), 0.0, 1.0)
    return result


def key_name(index, in_betweens):
    n = step_count(in_betweens)
    return "Target" if index == n else f"In-between {index} (t {index / n:.3f})"


def add_keys(obj, shapes):
    """Adds Basis from the mesh and one relative key per shape after it (shapes[-1] is Target); the key
    blocks after Basis, in order."""
    obj.shape_key_add(name="Basis", from_mix=False)
    in_betweens = len(shapes) - 1
    blocks = []
    for index, shape in enumerate(shapes, start=1):
        block = obj.shape_key_add(name=key_name(index, in_betweens), from_mix=False)
        block.data.foreach_set("co", np.ascontiguousarray(shape, dtype=np.float32).ravel())
        block.slider_min, block.slider_max = 0.0, 1.0
        blocks.append(block)
    return blocks


def _fcurves(id_data):
    animation = id_data.animation_data
    return animation.action.fcurves if animation is not None and animation.action is not None else ()


def control_fcurve(obj):
    return next((fc for fc in _fcurves(obj) if fc.data_path == f'["{CONTROL}"]'), None)


def key_action(obj, blocks, frame_start, frame_end):
    """Keys each block's value at every frame from frame_start to frame_end to the weight its driver
    gives there, read from the control's fcurve on obj (keyframe_insert keys the value set here even
    where a driver overrides it)."""
    control = control_fcurve(obj)
    frames = np.arange(frame_start, frame_end + 1)
    morph = [control.evaluate(float(f)) if control is not None else obj[CONTROL] for f in frames]
    values = weights(morph, len(blocks) - 1)
    for column, block in enumerate(blocks):
        for frame, value in zip(frames, values[:, column]):
            block.value = float(value)
            block.keyframe_insert("value", frame=float(frame), group="meshmorph")
        block.value = 0.0
    key = obj.data.shape_keys
    for fcurve in _fcurves(key):
        for point in fcurve.keyframe_points:
            point.interpolation = "LINEAR"  # the weights are piecewise linear between the samples
    return key.animation_data.action if key.animation_data else None


def drive(obj, blocks):
    """Drives each block's value from obj's control by its simple expression."""
    in_betweens = len(blocks) - 1
    for index, block in enumerate(blocks, start=1):
        driver = block.driver_add("value").driver
        driver.type = "SCRIPTED"
        variable = driver.variables.new()
        variable.name = CONTROL
        variable.type = "SINGLE_PROP"
        variable.targets[0].id_type = "OBJECT"
        variable.targets[0].id = obj
        variable.targets[0].data_path = f'["{CONTROL}"]'
        driver.expression = expression(index, in_betweens)
        # Blender runs simple expressions without Python; anything else needs auto-run on the farm.
        assert driver.is_simple_expression, driver.expression


def rekey(obj):
    """Samples the shape-key action again from the control's fcurve, over its keyed frames (whole
    frames), after the control was retimed; returns that (start, end), or None when the control has
    no keys. The key blocks are the bake's: Basis, the in-betweens, Target."""
    control = control_fcurve(obj)
    if control is None or not control.keyframe_points:
        return None
    low, high = control.range()
    start, end = int(np.floor(low)), int(np.ceil(high))
    key = obj.data.shape_keys
    for fcurve in [fc for fc in _fcurves(key) if fc.data_path.startswith("key_blocks[")]:
        key.animation_data.action.fcurves.remove(fcurve)
    key_action(obj, list(key.key_blocks)[1:], start, end)
    return start, end
