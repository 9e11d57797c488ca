"""Bounded, explicit caches: every module-level cache of graspq_core is one of these.

A :class:`BoundedCache` keeps at most ``maxsize`` entries and drops the least recently used first,
calling ``on_evict(value)`` (e.g. to close a pybullet client) when it does. A :class:`SharedPool`
lends values to one thread at a time and keeps at most ``max_idle`` idle ones.
"""

import contextlib
import threading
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


class SharedPool:
    """Values of a key lent to one thread at a time; idle ones kept for the next borrower.

    For things a thread must have to itself while it uses them (a pybullet client) but that are
    worth keeping between uses. Keeping one per thread instead makes memory grow with how many
    threads happen to meet each key; a pool holds, for each key, as many values as were in use at
    once, and at most ``max_idle`` idle ones in all (the least recently returned closed first).

    Parameters
    ----------
    max_idle : int >= 1
    on_evict : callable(value) or None, called for every idle value dropped (also by
        :meth:`clear`)
    alive : callable(value) -> bool or None; an idle value found not alive is dropped (without
        ``on_evict``) instead of lent
    """

    def __init__(self, max_idle, on_evict=None, alive=None):
        if int(max_idle) < 1:
            raise ValueError(f'max_idle must be >= 1, got {max_idle}')
        self.max_idle = int(max_idle)
        self.on_evict = on_evict
        self.alive = alive
        #: values made so far (a value made again after its eviction counts again)
        self.made = 0
        self._idle = OrderedDict()   # id(value) -> (key, value), least recently returned first
        self._lent = 0
        self._lock = threading.Lock()

    def idle(self):
        """The number of idle values kept."""
        with self._lock:
            return len(self._idle)

    def lent(self):
        """The number of values in use now."""
        with self._lock:
            return self._lent

    def values(self):
        """The idle values (least recently returned first); for inspection."""
        with self._lock:
            return [value for _, value in self._idle.values()]

    def borrow(self, key, make):
        """A context manager giving a value of ``key`` for the caller alone: the most recently
        returned idle one, else ``make()``; it is returned to the pool at the end of the block."""
        @contextlib.contextmanager
        def lend():
            value = self._take(key)
            if value is None:
                value = make()
                with self._lock:
                    self.made += 1
                    self._lent += 1
            try:
                yield value
            finally:
                self._give_back(key, value)

        return lend()

    def _take(self, key):
        with self._lock:
            matches = [ident for ident, (k, _) in self._idle.items() if k == key]
            while matches:
                _, value = self._idle.pop(matches.pop())
                if self.alive is None or self.alive(value):
                    self._lent += 1
                    return value
        return None

    def _give_back(self, key, value):
        dropped = []
        with self._lock:
            self._lent -= 1
            self._idle[id(value)] = (key, value)
            while len(self._idle) > self.max_idle:
                dropped.append(self._idle.popitem(last=False)[1][1])
        for value in dropped:   # outside the lock: closing may take a while
            self._drop(value)

    def clear(self):
        """Drop every idle value (values in use are dropped when returned only if over
        ``max_idle``)."""
        with self._lock:
            dropped = [value for _, value in self._idle.values()]
            self._idle.clear()
        for value in dropped:
            self._drop(value)

    def _drop(self, value):
        if self.on_evict is not None:
            self.on_evict(value)
