"""A column-wise result: becomes a pandas DataFrame, or a list of dicts without pandas."""

import os
from typing import Dict, List, Optional


def load_pandas(want: Optional[bool]):
    """Returns the pandas module to build DataFrames with, or None for lists of dicts.

    want None: pandas if it imports and $DPWSWEEP_NO_PANDAS is unset (or "0" / "");
    False: never; True: pandas, or ImportError saying how to get it.
    """
    if want is False:
        return None
    if want is None and os.environ.get("DPWSWEEP_NO_PANDAS", "") not in ("", "0"):
        return None
    try:
        import pandas
    except ImportError as e:
        if want:
            raise ImportError("dpwsweep.open(..., pandas=True): pandas is not installed "
                              "(Debian: apt-get install python3-pandas; or pip install pandas)"
                              ) from e
        return None
    return pandas


class Table:
    """Rows collected column by column; the column order is the order of first use."""

    def __init__(self, columns: List[str] = ()):
        self._cols: Dict[str, list] = {c: [] for c in columns}
        self._n = 0

    def add(self, row: dict) -> None:
        """Appends `row`; a column it lacks gets None, a new column None in earlier rows."""
        for k in row:
            if k not in self._cols:
                self._cols[k] = [None] * self._n
        for k, col in self._cols.items():
            col.append(row.get(k))
        self._n += 1

    def drop_empty(self, columns) -> None:
        """Removes those of `columns` that are None in every row."""
        for c in columns:
            if c in self._cols and all(v is None for v in self._cols[c]):
                del self._cols[c]

    def last(self, column: str):
        """Returns the value of `column` in the last row (the table is not empty)."""
        return self._cols[column][-1]

    def __len__(self) -> int:
        return self._n

    def build(self, pandas):
        """Returns a DataFrame (with `pandas`) or a list of dicts (with None)."""
        if pandas is not None:
            return pandas.DataFrame(self._cols, columns=list(self._cols))
        names = list(self._cols)
        return [dict(zip(names, vals)) for vals in zip(*self._cols.values())]


def jobs_last_id(jobs: Table):
    """Returns (sweep, job_id) of the last row of a table of jobs, or None when empty."""
    if len(jobs) == 0:
        return None
    return jobs.last("sweep"), jobs.last("job_id")


def build_repeated(pandas, left: Table, counts: List[int], right: Dict[str, list]):
    """Returns the rows of `left`, row i repeated counts[i] times, beside the columns of
    `right` (each of sum(counts) values): a DataFrame (with `pandas`) or a list of dicts."""
    if pandas is not None:
        import numpy
        jobs = left.build(pandas)
        index = numpy.repeat(numpy.arange(len(counts)), counts)
        expanded = jobs.take(index).reset_index(drop=True)
        return pandas.concat([expanded, pandas.DataFrame(right, columns=list(right))], axis=1)
    out = []
    names = list(right)
    values = list(zip(*right.values()))
    pos = 0
    for base, k in zip(left.build(None), counts):
        for row in values[pos:pos + k]:
            d = dict(base)
            d.update(zip(names, row))
            out.append(d)
        pos += k
    return out
