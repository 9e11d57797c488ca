"""Outputs are regular files, written whole or not at all, and their errors name the path."""

import errno
import os

import pytest

from graspq_core.errors import InputError
from graspq_core.files import atomic_write, check_output_path, kind_of, save_figure


def test_a_new_file_is_written_and_an_old_one_replaced(tmp_path):
    path = tmp_path / 'tries.csv'
    with atomic_write(path) as handle:
        handle.write('a\n')
    path_mode = os.stat(path).st_mode & 0o777
    with atomic_write(path) as handle:
        handle.write('b\n')
    assert path.read_text() == 'b\n'
    assert os.listdir(tmp_path) == ['tries.csv']
    # created like open() creates files (umask), not with mkstemp's 0600
    umask = os.umask(0)
    os.umask(umask)
    assert path_mode == 0o666 & ~umask


@pytest.mark.parametrize('make, kind', [
    (lambda p: os.mkfifo(p), 'a FIFO'),
    (lambda p: os.symlink(p.parent / 'elsewhere', p), 'a symbolic link'),
    (lambda p: p.mkdir(), 'a folder'),
])
def test_what_is_not_a_regular_file_is_refused_and_left_alone(tmp_path, make, kind):
    path = tmp_path / 'out.csv'
    make(path)
    with pytest.raises(InputError, match=f'out.csv is {kind}, not a regular file'):
        with atomic_write(path) as handle:
            handle.write('x')
    assert kind_of(path) == kind
    assert not (tmp_path / 'elsewhere').exists()   # a link's target is not created either
    assert sorted(os.listdir(tmp_path)) == ['out.csv']


def test_a_device_is_refused():
    with pytest.raises(InputError, match='/dev/null is a character device'):
        check_output_path('/dev/null')


def test_a_failed_write_keeps_the_old_file_and_names_the_path(tmp_path):
    path = tmp_path / 'tries.csv'
    path.write_text('recorded\n')
    with pytest.raises(OSError) as caught:
        with atomic_write(path) as handle:
            handle.write('half')
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))   # as a full disk reports it
    assert caught.value.filename == str(path) and caught.value.errno == errno.ENOSPC
    assert path.read_text() == 'recorded\n'
    assert os.listdir(tmp_path) == ['tries.csv']


def test_an_error_of_the_content_keeps_the_old_file(tmp_path):
    path = tmp_path / 'tries.csv'
    path.write_text('recorded\n')
    with pytest.raises(ValueError):
        with atomic_write(path) as handle:
            handle.write('half')
            raise ValueError('a bad row')
    assert path.read_text() == 'recorded\n'
    assert os.listdir(tmp_path) == ['tries.csv']


def test_a_figure_is_saved_in_the_format_of_its_extension(tmp_path):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(1, 1))
    FigureCanvasAgg(fig)
    save_figure(fig, tmp_path / 'a.png')
    save_figure(fig, tmp_path / 'a.svg')
    assert (tmp_path / 'a.png').read_bytes()[:4] == b'\x89PNG'
    assert b'<svg' in (tmp_path / 'a.svg').read_bytes()[:400]


def test_an_input_that_is_not_a_regular_file_is_refused_before_it_is_opened(tmp_path):
    from graspq_core.files import check_input_file
    os.mkfifo(tmp_path / 'a.obj')   # opening it to read would wait for a writer
    with pytest.raises(InputError, match='a.obj is a FIFO, not a regular mesh'):
        check_input_file(tmp_path / 'a.obj', 'mesh')
    with pytest.raises(InputError, match='is a folder, not a regular file'):
        check_input_file(tmp_path)
    with pytest.raises(InputError, match='no such bag file'):
        check_input_file(tmp_path / 'missing.mcap', 'bag file')
    (tmp_path / 'real.obj').write_text('v 0 0 0\n')
    os.symlink(tmp_path / 'real.obj', tmp_path / 'link.obj')
    check_input_file(tmp_path / 'link.obj', 'mesh')   # a link to a regular file is read
