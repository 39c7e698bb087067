"""Real input for Blender's window in the GUI tests: pointer moves, clicks, wheel steps and keys through the XTest
extension of the (virtual) X server, which Blender receives exactly as a user's input. Blender's own
Window.event_simulate needs --enable-event-simulate, which the registered test commands do not pass."""

import ctypes
import os
import struct
import zlib

BUTTON_LEFT, BUTTON_RIGHT, WHEEL_DOWN = 1, 3, 5


class _XImage(ctypes.Structure):
    """The leading fields of Xlib's XImage, as far as a copy of the pixels needs."""
    _fields_ = [("width", ctypes.c_int), ("height", ctypes.c_int), ("xoffset", ctypes.c_int), ("format", ctypes.c_int),
                ("data", ctypes.POINTER(ctypes.c_ubyte)), ("byte_order", ctypes.c_int), ("bitmap_unit", ctypes.c_int),
                ("bitmap_bit_order", ctypes.c_int), ("bitmap_pad", ctypes.c_int), ("depth", ctypes.c_int),
                ("bytes_per_line", ctypes.c_int), ("bits_per_pixel", ctypes.c_int)]


class XTest:
    def __init__(self):
        try:
            self.xlib, self.xtst = ctypes.CDLL("libX11.so.6"), ctypes.CDLL("libXtst.so.6")
        except OSError as error:
            raise RuntimeError(f"the XTest library is missing ({error}): apt-get install libxtst6") from error
        void, integer, unsigned, ulong = ctypes.c_void_p, ctypes.c_int, ctypes.c_uint, ctypes.c_ulong
        self.xlib.XOpenDisplay.restype = void
        self.xlib.XOpenDisplay.argtypes = [ctypes.c_char_p]
        self.xlib.XFlush.argtypes = [void]
        self.xlib.XDisplayHeight.argtypes = [void, integer]
        self.xlib.XStringToKeysym.restype = ulong
        self.xlib.XStringToKeysym.argtypes = [ctypes.c_char_p]
        self.xlib.XKeysymToKeycode.restype = ctypes.c_ubyte
        self.xlib.XKeysymToKeycode.argtypes = [void, ulong]
        self.xtst.XTestFakeMotionEvent.argtypes = [void, integer, integer, integer, ulong]
        self.xtst.XTestFakeButtonEvent.argtypes = [void, unsigned, integer, ulong]
        self.xtst.XTestFakeKeyEvent.argtypes = [void, unsigned, integer, ulong]
        self.xlib.XDefaultRootWindow.restype = ulong
        self.xlib.XDefaultRootWindow.argtypes = [void]
        self.xlib.XGetImage.restype = ctypes.POINTER(_XImage)
        self.xlib.XGetImage.argtypes = [void, ulong, integer, integer, unsigned, unsigned, ulong, integer]
        self.xlib.XFree.argtypes = [void]
        self.xlib.XSync.argtypes = [void, integer]
        self.display = self.xlib.XOpenDisplay(None)
        if not self.display:
            raise RuntimeError(f"cannot open the X display {os.environ.get('DISPLAY')!r}")
        self.height = self.xlib.XDisplayHeight(self.display, 0)

    def move(self, window, x, y):
        """Moves the pointer to Blender's window coordinates (x, y), rounded to the pixel; Blender counts pixel rows
        up from the bottom (row 0 the lowest: it takes X's row r for height - 1 - r), X down from the top."""
        row = self.height - 1 - round(window.y + y)
        self.xtst.XTestFakeMotionEvent(self.display, -1, round(window.x + x), row, 0)
        self.xlib.XFlush(self.display)

    def button(self, button, pressed):
        """Presses or releases a button; a drag is press, moves and release, each in its own timer tick (sent at
        once, Blender takes them for a click before it sees the region edge under the pointer)."""
        self.xtst.XTestFakeButtonEvent(self.display, button, pressed, 0)
        self.xlib.XFlush(self.display)

    def click(self, button=BUTTON_LEFT):
        self.button(button, True)
        self.button(button, False)

    def key(self, name, pressed=None):
        """Presses and releases the key of an X keysym name ("Escape", "Return"); with pressed True or False only
        presses or releases it (a modifier held over other input: "Control_L")."""
        code = self.xlib.XKeysymToKeycode(self.display, self.xlib.XStringToKeysym(name.encode()))
        for state in ((True, False) if pressed is None else (pressed,)):
            self.xtst.XTestFakeKeyEvent(self.display, code, state, 0)
        self.xlib.XFlush(self.display)


    def screenshot(self, window, path):
        """Saves what the X server shows of Blender's window as an RGB PNG: the pixels on screen, read back from the
        server. Blender 4.3 under Xvfb with Mesa's llvmpipe reads its own front buffer as black
        (bpy.ops.screen.screenshot gives an all-black picture), while the server holds what it drew."""
        self.xlib.XSync(self.display, 0)
        top = self.height - round(window.y + window.height)
        image = self.xlib.XGetImage(self.display, self.xlib.XDefaultRootWindow(self.display), round(window.x), top,
                                    window.width, window.height, 0xFFFFFFFF, 2)  # AllPlanes, ZPixmap
        if not image:
            raise RuntimeError("XGetImage failed")
        try:
            ximage = image.contents
            if ximage.bits_per_pixel != 32 or ximage.byte_order != 0:  # the 24-bit screen of the tests: B, G, R, x
                raise RuntimeError(f"unexpected X image layout: {ximage.bits_per_pixel} bpp, order {ximage.byte_order}")
            size = ximage.bytes_per_line * ximage.height
            raw = ctypes.string_at(ximage.data, size)
            rows = [raw[y * ximage.bytes_per_line:y * ximage.bytes_per_line + 4 * ximage.width]
                    for y in range(ximage.height)]
            width, height = ximage.width, ximage.height
        finally:
            self.xlib.XFree(ximage.data)
            self.xlib.XFree(image)
        scanlines = b"".join(b"\0" + _bgrx_to_rgb(row) for row in rows)
        _write_png(path, width, height, scanlines)


def _bgrx_to_rgb(row):
    rgb = bytearray(len(row) // 4 * 3)
    rgb[0::3], rgb[1::3], rgb[2::3] = row[2::4], row[1::4], row[0::4]
    return bytes(rgb)


def _write_png(path, width, height, scanlines):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)  # 8-bit RGB
    with open(path, "wb") as file:
        file.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(scanlines, 6))
                   + chunk(b"IEND", b""))


_xtest = None


def xtest():
    """One connection for the whole test."""
    global _xtest
    if _xtest is None:
        _xtest = XTest()
    return _xtest
