"""graspq's benchmarks: speed and memory targets, kept outside the installed library.

``graspq bench NAME`` runs one (``--json`` for machine-readable figures), ``make bench`` runs all
of them and writes ``bench/results.md``. Each module has ``run(args) -> exit status`` and may have
``add_arguments(parser)`` for options of its own; :data:`BENCHES` lists them in ``make bench``
order (but for those in :data:`MANUAL`). The package is installed (editable) by
``tools/setup.sh`` next to graspq_core.
"""

#: name -> module of this package
BENCHES = {
    'metrics': 'metrics',
    'candidates': 'candidates',
    'closure': 'closure',
    'meshes': 'meshes',
    'execute': 'execute',
    'bags': 'bags',
    'learning': 'learning',
    'analysis': 'analysis',
    'hands': 'hands',
    'rank': 'rank',
    'tables': 'tables',
    'fidelity': 'fidelity',
    'engine': 'engine',
    'ranking': 'ranking',
    'sampler': 'sampler',
    'soak': 'soak',
    'ros-backend': 'ros_backend',
    'startup': 'startup',
}
#: Benchmarks ``make bench`` leaves out (they run for long); run them by name.
MANUAL = ('soak', 'ros-backend', 'sampler')
