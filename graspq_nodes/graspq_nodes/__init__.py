"""graspq_nodes: thin rclpy nodes over graspq_core."""

import os as _os
import signal as _signal
import sys as _sys


def _quiet_early_exit(signum, frame):
    # a node asked to stop while it still imports its libraries (seconds under load) leaves
    # with status 0 instead of a KeyboardInterrupt traceback; spin.run installs the real handlers
    raise SystemExit(0)


# Only in a node process (an installed executable of this package), never in a library user.
if f'{_os.sep}lib{_os.sep}graspq_nodes{_os.sep}' in (_sys.argv[0] if _sys.argv else ''):
    for _s in (_signal.SIGINT, _signal.SIGTERM, _signal.SIGHUP):
        _signal.signal(_s, _quiet_early_exit)
