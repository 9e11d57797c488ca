"""A report folder per analysis run: ``report.md`` with its tables, PNGs and CSVs beside it.

The markdown uses relative links only, so a folder can be moved or attached as it is.
"""

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd


def format_value(value, digits=4):
    """One table cell: floats with ``digits`` decimals (scientific when tiny), the rest as text."""
    if isinstance(value, (float, np.floating)):
        if math.isnan(value):
            return 'nan'
        if math.isinf(value):
            return 'inf' if value > 0 else '-inf'
        if value != 0 and abs(value) < 10 ** -digits:
            return f'{value:.2e}'
        return f'{value:.{digits}f}'
    if isinstance(value, tuple):
        return '(' + ', '.join(format_value(v, digits) for v in value) + ')'
    return str(value).replace('|', '\\|').replace('\n', ' ')


def markdown_table(frame, digits=4, index=True):
    """A DataFrame as a GitHub markdown table.

    Parameters
    ----------
    frame : pandas.DataFrame
    digits : int
        Decimals of float cells.
    index : bool
        Write the index as the first column(s).

    Returns
    -------
    str
    """
    frame = frame.copy()
    if index:
        frame = frame.reset_index()
    header = [str(c) if not isinstance(c, tuple) else ' '.join(map(str, c))
              for c in frame.columns]
    lines = ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
    for row in frame.itertuples(index=False):
        lines.append('| ' + ' | '.join(format_value(v, digits) for v in row) + ' |')
    return '\n'.join(lines)


class Report:
    """Collects the sections of one run's ``report.md``.

    Parameters
    ----------
    out_dir : str or Path
        The report folder; created when the report is written.
    title : str
    """

    def __init__(self, out_dir, title):
        self.out_dir = Path(out_dir)
        self.title = title
        self.parts = []

    def heading(self, text, level=2):
        self.parts.append('#' * level + ' ' + text)

    def text(self, text):
        self.parts.append(text)

    def table(self, frame, digits=4, index=True, caption=None):
        if caption:
            self.parts.append(f'*{caption}*')
        self.parts.append(markdown_table(frame, digits, index))

    def markdown(self, text):
        self.parts.append(text)

    def image(self, path, caption=''):
        rel = Path(path).resolve().relative_to(self.out_dir.resolve())
        self.parts.append(f'![{caption}]({rel.as_posix()})')

    def csv(self, frame, name, index=True):
        """Write a table beside the report and return its path."""
        path = self.out_dir / name
        path.parent.mkdir(parents=True, exist_ok=True)
        frame.to_csv(path, index=index)
        return path

    def json(self, data, name):
        """Write a JSON file beside the report and return its path."""
        path = self.out_dir / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(data, indent=2, default=_json_default) + '\n')
        return path

    def write(self):
        """Write ``report.md``; returns its path."""
        self.out_dir.mkdir(parents=True, exist_ok=True)
        path = self.out_dir / 'report.md'
        path.write_text(f'# {self.title}\n\n' + '\n\n'.join(self.parts) + '\n')
        return path


def _json_default(value):
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating,)):
        return None if not np.isfinite(value) else float(value)
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (pd.Series, pd.DataFrame)):
        return value.to_dict()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f'{type(value).__name__} is not JSON serialisable')
