"""A sweep results database opened read-only: tables, views and queries as pandas DataFrames
(numpy structured arrays when pandas is missing or not wanted), the units of their columns,
and the particle states stored as blobs."""

import os
import sqlite3

import numpy as np

from . import blobs

try:
    import pandas
except ImportError:  # pragma: no cover - depends on the machine
    pandas = None

#: Where sweep looks without --db (orchestrator/include/.../database_path.hpp).
DEFAULT_DATABASE = "results/sweep.db"


def default_path():
    """$SWEEP_DB when set and not empty, else results/sweep.db (as `sweep` itself)."""
    return os.environ.get("SWEEP_DB") or DEFAULT_DATABASE


class Database:
    """A sweep database, read-only. `use_pandas`: None uses pandas when it is installed."""

    def __init__(self, path=None, use_pandas=None):
        self.path = os.fspath(path) if path is not None else default_path()
        if not os.path.isfile(self.path):
            raise FileNotFoundError(f"{self.path}: no such database")
        if use_pandas and pandas is None:
            raise ImportError("pandas is not installed (apt-get install python3-pandas)")
        self.use_pandas = pandas is not None if use_pandas is None else bool(use_pandas)
        uri = "file:" + os.path.abspath(self.path).replace("?", "%3f").replace("#", "%23")
        self.connection = sqlite3.connect(uri + "?mode=ro", uri=True)
        self._units = None

    def close(self):
        self.connection.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # ---- tables ----------------------------------------------------------------------

    def tables(self):
        """Names of the tables and views, tables first."""
        rows = self.connection.execute(
            "SELECT name FROM sqlite_master WHERE type IN ('table', 'view') "
            "AND name NOT LIKE 'sqlite_%' ORDER BY type = 'view', name").fetchall()
        return [name for (name,) in rows]

    def query(self, sql, parameters=(), units_of=None):
        """The rows of `sql` as a DataFrame (or a structured array). `units_of`: a table
        whose units the result's attrs["units"] (DataFrame) names."""
        cursor = self.connection.execute(sql, parameters)
        columns = [c[0] for c in cursor.description] if cursor.description else []
        rows = cursor.fetchall()
        if self.use_pandas:
            frame = pandas.DataFrame.from_records(rows, columns=columns)
            if units_of is not None:
                units = self.units(units_of)
                frame.attrs["units"] = {c: units.get(c) for c in columns}
            return frame
        return structured_array(columns, rows)

    def table(self, name, where=None, parameters=()):
        """A whole table or view (`where`: an SQL condition on it, with ? parameters)."""
        if name not in self.tables():
            raise KeyError(f"{self.path}: no table or view {name!r} (there are: "
                           + ", ".join(self.tables()) + ")")
        sql = f'SELECT * FROM "{name}"' + (f" WHERE {where}" if where else "")
        return self.query(sql, parameters, units_of=name)

    def __getattr__(self, name):
        # db.runs, db.results, db.hysteresis ...: the table of that name.
        if name.startswith("_") or name in ("connection", "path", "use_pandas"):
            raise AttributeError(name)
        if name in self.tables():
            return self.table(name)
        raise AttributeError(f"{self.path}: no table or view {name!r}")

    # ---- units -----------------------------------------------------------------------

    def has_units(self):
        return "units" in self.tables()

    def units(self, table=None):
        """{column: unit} of a table or view ("" dimensionless or no quantity, None not
        declared); without `table`, {table: {column: unit}}. Empty for a database written
        before the units table (open it once with `sweep run` of a newer sweep)."""
        if self._units is None:
            self._units = {}
            if self.has_units():
                for t, c, unit, _ in self.connection.execute(
                        "SELECT table_name, column_name, unit, description FROM units"):
                    self._units.setdefault(t, {})[c] = unit
        if table is None:
            return {t: dict(columns) for t, columns in self._units.items()}
        return dict(self._units.get(table, {}))

    def describe(self, table):
        """[(column, unit, description)] of a table or view, in column order."""
        if not self.has_units():
            return []
        return self.connection.execute(
            "SELECT u.column_name, u.unit, u.description FROM units u "
            "JOIN pragma_table_info(?1) c ON c.name = u.column_name "
            "WHERE u.table_name = ?1 ORDER BY c.cid", (table,)).fetchall()

    # ---- particle states -------------------------------------------------------------

    def resolve_run_id(self, id_or_prefix):
        """The run id that `id_or_prefix` starts (as `sweep export` takes it)."""
        if not id_or_prefix or any(ch in id_or_prefix for ch in "%_"):
            raise KeyError(f"{self.path}: no run {id_or_prefix!r}")
        found = [r for (r,) in self.connection.execute(
            "SELECT run_id FROM runs WHERE run_id LIKE ? || '%' LIMIT 3", (id_or_prefix,))]
        if len(found) != 1:
            raise KeyError(f"{self.path}: " + (f"no run {id_or_prefix!r}" if not found else
                           f"{id_or_prefix!r} is the start of several runs"))
        return found[0]

    def final_state(self, run_id, verify=True):
        """The state a run ended in (None if it kept none)."""
        row = self.connection.execute(
            "SELECT state FROM final_states WHERE run_id = ?",
            (self.resolve_run_id(run_id),)).fetchone()
        return blobs.decode_state(row[0], verify) if row else None

    def frames(self, run_id):
        """[(frame, State)] of a run whose config set frame_interval, in order."""
        rows = self.connection.execute(
            "SELECT frame, state FROM frames WHERE run_id = ? ORDER BY frame",
            (self.resolve_run_id(run_id),)).fetchall()
        return [(frame, blobs.decode_state(blob)) for frame, blob in rows]

    def checkpoint(self, run_id, verify=True):
        """The checkpoint of a run in flight (None if it has none)."""
        row = self.connection.execute(
            "SELECT blob FROM checkpoints WHERE run_id = ?",
            (self.resolve_run_id(run_id),)).fetchone()
        return blobs.decode_checkpoint(row[0], verify) if row else None

    def run_parameter(self, run_id, column):
        """One column of a run's row in `runs` (d, R, Cv ...)."""
        row = self.connection.execute(f'SELECT "{column}" FROM runs WHERE run_id = ?',
                                      (self.resolve_run_id(run_id),)).fetchone()
        return row[0] if row else None


def open(path=None, use_pandas=None):  # noqa: A001 - the package's entry point
    """Opens a sweep database read-only (default: $SWEEP_DB, else results/sweep.db)."""
    return Database(path, use_pandas)


def structured_array(columns, rows):
    """Rows as a numpy structured array: float64 for numbers with NULLs (NaN) or reals,
    int64 for whole numbers, object for text and blobs."""
    dtypes = []
    for k, name in enumerate(columns):
        values = [row[k] for row in rows]
        present = [x for x in values if x is not None]
        if present and all(isinstance(x, int) and not isinstance(x, bool) for x in present) \
                and len(present) == len(values):
            dtypes.append((name, "i8"))
        elif present and all(isinstance(x, (int, float)) for x in present):
            dtypes.append((name, "f8"))
        else:
            dtypes.append((name, "O"))
    out = np.empty(len(rows), dtype=dtypes)
    for k, (name, kind) in enumerate(dtypes):
        if kind == "f8":
            out[name] = [np.nan if row[k] is None else row[k] for row in rows]
        else:
            out[name] = [row[k] for row in rows]
    return out
