"""Settings of the execution world and protocol: ``config.yaml`` next to this module + overrides.

Every value has a documented default in ``config.yaml``; a user file or a dict of overrides
replaces single keys (``{'friction': {'hand_object': 0.8}}``), so partial files are fine.
"""

import copy
from pathlib import Path

import yaml

from graspq_core.errors import InputError

DEFAULT_PATH = Path(__file__).resolve().parent / 'config.yaml'


class Section(dict):
    """A config section: a dict whose keys also read as attributes."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None


def _merge(base, override, where=''):
    for key, value in (override or {}).items():
        if key not in base:
            raise InputError(f'unknown execution setting {where}{key!r}')
        if isinstance(base[key], dict):
            if not isinstance(value, dict):
                raise InputError(f'execution setting {where}{key} must be a mapping')
            _merge(base[key], value, f'{where}{key}.')
        else:
            base[key] = value
    return base


def _sections(data):
    return Section({k: _sections(v) if isinstance(v, dict) else v for k, v in data.items()})


def _read(path):
    try:
        return yaml.safe_load(Path(path).read_text()) or {}
    except OSError as exc:
        raise InputError(f'cannot read execution config {path}: {exc.strerror}') from None
    except yaml.YAMLError as exc:
        raise InputError(f'{path} is not valid YAML: {str(exc).splitlines()[0]}') from None


def load_config(path=None, overrides=None):
    """The execution settings.

    Parameters
    ----------
    path : str or Path or None, a YAML file overriding some defaults
    overrides : dict or None, nested like the file, applied last

    Returns
    -------
    Section, nested; ``cfg.friction.hand_object`` etc.
    """
    data = copy.deepcopy(_read(DEFAULT_PATH))
    if path is not None:
        _merge(data, _read(path))
    _merge(data, overrides)
    cfg = _sections(data)
    for name in ('timestep', 'solver_iterations'):
        if not float(cfg.physics[name]) > 0:
            raise InputError(f'physics.{name} must be positive, got {cfg.physics[name]}')
    for name, value in cfg.friction.items():
        if not float(value) >= 0:
            raise InputError(f'friction.{name} must be >= 0, got {value}')
    if len(cfg.arm.initial_joints) != 7:
        raise InputError('arm.initial_joints must list the 7 joint angles of the iiwa')
    return cfg
