"""Command-line settings with their ranges: an argparse ``type`` per kind of value.

A value outside its range is refused where it is parsed, as ``graspq CMD: error: argument
--x: must be ...`` and exit status 2 (:class:`OneLineParser`), instead of reaching the library
as a traceback or, worse, as a result computed from nonsense (``--cone-edges 2`` gave tries
with every metric empty).
"""

import argparse
import math
import sys

from graspq_core.constants import MAX_CONE_EDGES, MAX_FRICTION


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr (``PROG: error: MESSAGE``) and exit
    status 2, like every other bad input to graspq; ``--help`` still prints the usage."""

    def error(self, message):
        print(f'{self.prog}: error: {message} (see {self.prog} --help)', file=sys.stderr)
        sys.exit(2)


def integer(low, high=None):
    """An argparse type: an int in [low, high] (``high=None``: no upper bound)."""
    def parse(text):
        try:
            value = int(text, 10)
        except ValueError:
            raise argparse.ArgumentTypeError(f'must be an integer, got {text!r}') from None
        if value < low or (high is not None and value > high):
            raise argparse.ArgumentTypeError(f'must be in {_interval(low, high)}, got {value}')
        return value
    parse.__name__ = 'integer'
    return parse


def real(low=None, high=None, low_open=False, high_open=False):
    """An argparse type: a finite float in the interval from ``low`` to ``high`` (open at an
    end when ``low_open`` / ``high_open``; ``None``: unbounded at that end)."""
    def parse(text):
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f'must be a number, got {text!r}') from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f'must be finite, got {text}')
        below = low is not None and (value <= low if low_open else value < low)
        above = high is not None and (value >= high if high_open else value > high)
        if below or above:
            raise argparse.ArgumentTypeError(
                f'must be in {_interval(low, high, low_open, high_open)}, got {value:g}')
        return value
    parse.__name__ = 'number'
    return parse


def _interval(low, high, low_open=False, high_open=False):
    left = '(-inf' if low is None else f'{"(" if low_open else "["}{_number(low)}'
    right = 'inf)' if high is None else f'{_number(high)}{")" if high_open else "]"}'
    return f'{left}, {right}'


def _number(value):
    return str(value) if isinstance(value, int) else f'{value:g}'


#: a random seed: numpy takes non-negative integers, scikit-learn's random_state 32 bits (the
#: services, which train nothing, take 0 .. 2^63 - 1)
SEED = integer(0, 2 ** 32 - 1)
#: a count of things to make (candidates, tries, objects, ...): at least one
COUNT = integer(1)
#: Coulomb friction coefficient and friction cone edges: the metrics' own ranges
FRICTION = real(0.0, MAX_FRICTION, low_open=True)
CONE_EDGES = integer(3, MAX_CONE_EDGES)
#: a share (of a data set, a probability): in [0, 1]
SHARE = real(0.0, 1.0)
#: a time span in seconds: not negative
SECONDS = real(0.0)
#: a percentile
PERCENTILE = real(0.0, 100.0)
#: the share of a data set held out for testing: neither none nor all of it
HELD_OUT_SHARE = real(0.0, 1.0, low_open=True, high_open=True)
