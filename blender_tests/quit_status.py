"""Runs a GUI test that ends by quitting Blender (bpy.ops.wm.quit_blender) and judges how Blender exited;
run with plain python3 by ctest: quit_status.py NAME -- COMMAND...

Blender 4 exits 0 from a quit, and that is required. Blender 3.x exits with its break flag instead
(WM_exit: exit(G.is_break == true)), which every Esc press in the window sets and nothing reachable
from Python clears: after a real Esc it exits 1 however cleanly it quits (without the add-on too). So
from Blender 3.x a 1 passes only when the output shows the test passed ("NAME: all checks passed"),
the worker gone at exit ("NAME: at exit the worker is gone") and Blender's own "Blender quit" as its
last line. A crash (a signal, Blender's crash report) or any other status fails.
"""

import re
import subprocess
import sys


def main(argv):
    if len(argv) < 4 or argv[2] != "--":
        raise SystemExit("usage: quit_status.py NAME -- COMMAND...")
    name, command = argv[1], argv[3:]
    process = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, errors="replace")
    sys.stdout.write(process.stdout)
    lines = [line for line in process.stdout.splitlines() if line.strip()]
    version = re.search(rf"^{re.escape(name)}: Blender (\d+)\.", process.stdout, re.MULTILINE)
    status = process.returncode
    if status == 0:
        print(f"quit_status: Blender exited 0")
        return 0
    clean = (f"{name}: all checks passed" in process.stdout
             and f"{name}: at exit the worker is gone" in process.stdout
             and bool(lines) and lines[-1] == "Blender quit" and "blender.crash.txt" not in process.stdout)
    if status == 1 and version is not None and int(version.group(1)) < 4 and clean:
        print("quit_status: Blender 3.x exited 1, its break flag after the test's Esc presses; the test passed "
              "and Blender quit cleanly")
        return 0
    print(f"quit_status: FAILED: Blender exited {status}" + (" (a signal)" if status < 0 else ""))
    return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
