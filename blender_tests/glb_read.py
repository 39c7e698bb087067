"""A reader of just enough of a .glb (binary glTF 2.0) for the export tests: the JSON chunk and the
accessors (plain and sparse) of the BIN chunk, as numpy arrays. Standard library and numpy only."""

import json
import struct

import numpy as np

_COMPONENTS = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}


class Glb:
    def __init__(self, path):
        data = open(path, "rb").read()
        magic, version, length = struct.unpack_from("<4sII", data, 0)
        if magic != b"glTF" or version != 2 or length != len(data):
            raise ValueError(f"{path}: not a glTF 2.0 binary ({magic!r}, version {version}, {length} bytes)")
        offset, self.json, self.bin = 12, None, b""
        while offset < len(data):
            size, kind = struct.unpack_from("<I4s", data, offset)
            chunk = data[offset + 8:offset + 8 + size]
            if kind == b"JSON":
                self.json = json.loads(chunk.decode("utf-8"))
            elif kind == b"BIN\x00":
                self.bin = chunk
            offset += 8 + size

    def _view(self, index, dtype, count, width, byte_offset=0):
        view = self.json["bufferViews"][index]
        start = view.get("byteOffset", 0) + byte_offset
        itemsize = np.dtype(dtype).itemsize * width
        stride = view.get("byteStride", itemsize)
        raw = np.frombuffer(self.bin, dtype=np.uint8, count=stride * (count - 1) + itemsize if count else 0,
                            offset=start)
        rows = np.lib.stride_tricks.as_strided(raw, shape=(count, itemsize), strides=(stride, 1)) if count else raw
        return np.ascontiguousarray(rows).view(dtype).reshape(count, width)

    def accessor(self, index):
        """(count, width) array of accessor `index`, float64 (normalized integers are not needed here)."""
        accessor = self.json["accessors"][index]
        dtype, width, count = _COMPONENTS[accessor["componentType"]], _WIDTH[accessor["type"]], accessor["count"]
        if "bufferView" in accessor:
            values = self._view(accessor["bufferView"], dtype, count, width, accessor.get("byteOffset", 0))
            values = values.astype(np.float64)
        else:
            values = np.zeros((count, width))
        sparse = accessor.get("sparse")
        if sparse:
            indices = sparse["indices"]
            where = self._view(indices["bufferView"], _COMPONENTS[indices["componentType"]], sparse["count"], 1,
                               indices.get("byteOffset", 0))[:, 0]
            given = sparse["values"]
            values[where.astype(np.int64)] = self._view(given["bufferView"], dtype, sparse["count"], width,
                                                        given.get("byteOffset", 0))
        return values
