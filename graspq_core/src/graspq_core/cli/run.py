"""``graspq run PACKAGE EXECUTABLE [ARGS...]``: the stand-in for ``ros2 run`` on machines
without ros2cli.

Executables are resolved exactly as ros2run does: the package's prefix is the first entry of
``AMENT_PREFIX_PATH`` whose ament index has a ``packages`` resource named PACKAGE; the executable
is a file with the executable bit under ``<prefix>/lib/PACKAGE`` (dot folders skipped); none or
several matches are errors.
"""

import os
import re
import sys

from graspq_core.errors import InputError, UnknownNameError

# REP 127 package names, as ament_index_python checks them.
_PACKAGE_NAME = re.compile(r'^(?!.*__)[a-z][a-z0-9_]*$')


def package_prefix(package, ament_prefix_path=None):
    """Return the install prefix of ``package`` from the ament index.

    ament_prefix_path : str or None, ``os.pathsep``-separated; default ``$AMENT_PREFIX_PATH``
    """
    if not _PACKAGE_NAME.match(package):
        raise InputError(f"'{package}' is not a valid package name")
    search = (ament_prefix_path if ament_prefix_path is not None
              else os.environ.get('AMENT_PREFIX_PATH', ''))
    prefixes = [p for p in search.split(os.pathsep) if p]
    if not prefixes:
        raise InputError('AMENT_PREFIX_PATH is not set: source env.sh (or install/setup.bash) '
                         'first')
    for prefix in prefixes:
        marker = os.path.join(prefix, 'share', 'ament_index', 'resource_index', 'packages', package)
        if os.path.isfile(marker):
            return prefix
    raise UnknownNameError(f"package '{package}' not found in the ament index on AMENT_PREFIX_PATH")


def executable_paths(package, ament_prefix_path=None):
    """All executables of ``package`` (paths under ``<prefix>/lib/<package>``), sorted."""
    base = os.path.join(package_prefix(package, ament_prefix_path), 'lib', package)
    found = []
    for dirpath, dirnames, filenames in os.walk(base):
        dirnames[:] = sorted(d for d in dirnames if not d.startswith('.'))
        for name in sorted(filenames):
            path = os.path.join(dirpath, name)
            if os.access(path, os.X_OK):
                found.append(path)
    return found


def find_executable(package, executable, ament_prefix_path=None):
    """Path of ``executable`` in ``package``; errors when there are none or several."""
    matches = [p for p in executable_paths(package, ament_prefix_path)
               if os.path.basename(p) == executable]
    if not matches:
        raise UnknownNameError(f"no executable '{executable}' found in package '{package}'")
    if len(matches) > 1:
        raise InputError(f"several executables '{executable}' in package '{package}': "
                         + ', '.join(matches))
    return matches[0]


def _run(args):
    if args.list or args.executable is None:
        for path in executable_paths(args.package):
            print(os.path.basename(path))
        return 0
    path = find_executable(args.package, args.executable)
    argv = [path] + list(args.argv)
    sys.stdout.flush()
    sys.stderr.flush()
    # Replace this process, as ros2 run does, so signals (Ctrl-C) reach the node directly.
    os.execv(path, argv)


def register(subparsers):
    parser = subparsers.add_parser(
        'run', help='run an executable of an installed ROS package (like ros2 run)',
        description='Resolve PACKAGE EXECUTABLE through the ament index on AMENT_PREFIX_PATH and '
                    'run it; arguments after the executable (e.g. --ros-args ...) are passed on.')
    parser.add_argument('package')
    parser.add_argument('executable', nargs='?')
    parser.add_argument('argv', nargs='...', help='arguments for the executable')
    parser.add_argument('--list', action='store_true', help="list the package's executables")
    parser.set_defaults(func=_run)
