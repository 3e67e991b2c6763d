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

    def add_block(self, constants: dict, columns: Dict[str, list]) -> None:
        """Appends len(next(iter(columns.values()))) rows: `constants` repeated in each, and
        the values of `columns` (lists of equal length) one per row."""
        n = len(next(iter(columns.values()))) if columns else 0
        row = dict(constants)
        row.update({k: None for k in columns})
        for k in row:
            if k not in self._cols:
                self._cols[k] = [None] * self._n
        for k, col in self._cols.items():
            if k in columns:
                col.extend(columns[k])
            else:
                col.extend([row.get(k)] * n)
        self._n += n

    def drop_empty(self, columns) -> None:
        """Removes those of `columns` that are None in every row."""
        for c in columns:
            if c in self._cols and all(v is None for v in self._cols[c]):
                del self._cols[c]

    def __len__(self) -> int:
        return self._n

    def build(self, pandas):
        """Returns a DataFrame (with `pandas`) or a list of dicts (with None)."""
        if pandas is not None:
            return pandas.DataFrame(self._cols, columns=list(self._cols))
        names = list(self._cols)
        return [dict(zip(names, vals)) for vals in zip(*self._cols.values())]
