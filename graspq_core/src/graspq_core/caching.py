"""Bounded, explicit caches: every module-level cache of graspq_core is one of these.

A cache keeps at most ``maxsize`` entries and drops the least recently used first, calling
``on_evict(value)`` (e.g. to close a pybullet client) when it does.
"""

from collections import OrderedDict


class BoundedCache:
    """A least-recently-used mapping of at most ``maxsize`` entries.

    Parameters
    ----------
    maxsize : int >= 1
    on_evict : callable(value) or None, called for every value dropped (also by :meth:`clear`)
    """

    def __init__(self, maxsize, on_evict=None):
        if int(maxsize) < 1:
            raise ValueError(f'maxsize must be >= 1, got {maxsize}')
        self.maxsize = int(maxsize)
        self.on_evict = on_evict
        self._items = OrderedDict()

    def __len__(self):
        return len(self._items)

    def __contains__(self, key):
        return key in self._items

    def get(self, key, make):
        """The value of ``key``, made by ``make()`` (and kept) when absent."""
        if key in self._items:
            self._items.move_to_end(key)
            return self._items[key]
        value = self._items[key] = make()
        while len(self._items) > self.maxsize:
            self._drop(self._items.popitem(last=False)[1])
        return value

    def clear(self):
        """Drop every entry."""
        while self._items:
            self._drop(self._items.popitem()[1])

    def _drop(self, value):
        if self.on_evict is not None:
            self.on_evict(value)
