"""Hand models (one folder per hand: ``<name>/hand.urdf`` + ``<name>/hand.yaml``).

>>> from graspq_core.hands import load_hand, list_hands
>>> hand = load_hand('barrett')
>>> hand.palm_offset, len(hand.preshapes)
"""

import os
from functools import cache
from pathlib import Path

from graspq_core.errors import UnknownNameError
from graspq_core.hands.model import HandModel, read_hand

HANDS_DIR = Path(__file__).resolve().parent

__all__ = ['HandModel', 'load_hand', 'list_hands', 'HANDS_DIR']


def list_hands():
    """Names of the built-in hands: the folders of this package holding a ``hand.yaml``.

    Returns
    -------
    list of str, sorted
    """
    return sorted(p.parent.name for p in HANDS_DIR.glob('*/hand.yaml'))


@cache
def _load(path: str) -> HandModel:
    return read_hand(path)


def load_hand(name: 'HandModel | str | os.PathLike[str]') -> HandModel:
    """Load a built-in hand by name, or a hand folder by path.

    Parameters
    ----------
    name : str or Path, a name from :func:`list_hands` or a folder with hand.yaml + hand.urdf

    Returns
    -------
    HandModel
    """
    if isinstance(name, HandModel):
        return name
    text = str(name)
    folder = HANDS_DIR / text
    if text in list_hands():
        return _load(str(folder))
    if Path(text).is_dir():
        return _load(str(Path(text).resolve()))
    raise UnknownNameError(f'unknown hand {text!r} (known: {", ".join(list_hands())}, '
                           'or a folder with hand.yaml and hand.urdf)')
