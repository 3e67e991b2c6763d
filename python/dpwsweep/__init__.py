"""Read dpwsweep results DBs from Python: sweeps, jobs, curves, cells and comparisons.

    import dpwsweep
    db = dpwsweep.open("results.db")
    db.cells("fig1-treasure-hunt-plain")           # = dpw-coordinator results --format json
    db.compare("fig1-treasure-hunt-plain")         # = dpw-coordinator compare --format json
    db.curves("fig1-treasure-hunt-plain", by="lambda")  # mean curves ± 95% CI

Each query returns a pandas DataFrame (parameters as columns) when pandas is installed,
a list of dicts otherwise. The DB is opened read-only and never written. Pure Python: the
standard library's sqlite3; pandas optional.
"""

from ._db import APPLICATION_ID, SCHEMA_VERSION, Database, DbError

__all__ = ["open", "Database", "DbError", "APPLICATION_ID", "SCHEMA_VERSION", "__version__"]
__version__ = "0.1.0"


def open(path, *, pandas=None, immutable=False) -> Database:  # noqa: A001 (dpwsweep.open)
    """Opens the results DB at `path` read-only and returns it as a Database.

    pandas: None (default) returns DataFrames when pandas imports and $DPWSWEEP_NO_PANDAS
    is unset, else lists of dicts; False always lists of dicts; True DataFrames or
    ImportError. immutable: read the file as an immutable snapshot (for a DB on a
    read-only file system: no WAL index is needed, changes made meanwhile are not seen).

    Raises FileNotFoundError (naming the path) for a missing file, and DbError for a file
    that is not a dpwsweep results DB (another SQLite file, a text file, an empty file)
    or whose schema is newer than this package knows.
    """
    return Database(path, pandas=pandas, immutable=immutable)
