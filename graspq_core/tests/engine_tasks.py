"""Small task functions for the engine tests (importable by Ray workers: conftest puts this
folder on their PYTHONPATH)."""

import os
import time

from graspq_core.errors import InputError

STATE = {'inits': 0}


def init(value):
    STATE['value'] = value
    STATE['inits'] += 1


def work(task):
    """(index, initializer value, inits in this process, pid) after sleeping task[1] s."""
    index, seconds = task
    time.sleep(seconds)
    return index, STATE.get('value'), STATE['inits'], os.getpid()


def fail(task):
    raise InputError(f'task {task} is bad')


def hand_file(_):
    """Where the worker sees the URDF of the hand it was initialized with, and whether it exists
    there."""
    hand = STATE['value']
    return str(hand.urdf_path), os.path.isfile(hand.urdf_path), os.getpid()
