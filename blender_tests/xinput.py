"""Real input for Blender's window in the GUI tests: pointer moves, clicks, wheel steps and keys through the XTest
extension of the (virtual) X server, which Blender receives exactly as a user's input. Blender's own
Window.event_simulate needs --enable-event-simulate, which the registered test commands do not pass."""

import ctypes
import os

BUTTON_LEFT, BUTTON_RIGHT, WHEEL_DOWN = 1, 3, 5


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

    def key(self, name):
        """Presses and releases the key of an X keysym name ("Escape", "Return")."""
        code = self.xlib.XKeysymToKeycode(self.display, self.xlib.XStringToKeysym(name.encode()))
        for pressed in (True, False):
            self.xtst.XTestFakeKeyEvent(self.display, code, pressed, 0)
        self.xlib.XFlush(self.display)


_xtest = None


def xtest():
    """One connection for the whole test."""
    global _xtest
    if _xtest is None:
        _xtest = XTest()
    return _xtest
