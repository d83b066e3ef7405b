"""The one reader of wbmo tables (the CSVs of src/wbmo/common/table.cc) for scripts/plot/ and
scripts/report/.

The format, as WriteCsv writes it and ReadCsv reads it:
  # key: value        metadata lines, before the header; the key is what stands between '#' and
                      the first ':', the value all after it (it may hold ':' and ','), both trimmed;
                      a '#' line without ':' is a plain comment
  name,name,...       the header: unique, non-empty column names
  1.5,-2,...          numeric rows, as many values as names
Blank lines are skipped, lines and values are trimmed of spaces, tabs and '\\r'.

One difference from ReadCsv: 'nan' and 'inf' are read (float() reads them), not refused, since
torques.csv (bench/lift_box_problem.cc) writes 'nan' where one roll-out stopped earlier.

    table = wbmo_table.read_table(path)
    table.meta                # {"set": "all", ...}, values as written (str)
    table.columns             # ["t", "ref:Waist.z", ...]
    table.rows                # [[0.0, 0.59, ...], ...] (floats)
    table.column("t")         # [0.0, 0.005, ...]
    table.by_name()           # {"t": [...], ...}
    table.array()             # numpy array, rows x columns (shape (0, n) without rows)
    table.arrays()            # {"t": numpy column, ...}

Only array() and arrays() import numpy: the report scripts run on a python3 without it.
"""

_BLANK = " \t\r"


class TableError(ValueError):
    """An unreadable table; the message names the file and the line."""


def _split(line):
    """Comma-separated values, trimmed (a trailing ',' gives an empty last value)."""
    return [item.strip(_BLANK) for item in line.split(",")]


class Table:
    def __init__(self, source, meta, columns, rows):
        self.source = source
        self.meta = meta
        self.columns = columns
        self.rows = rows

    def column(self, name):
        try:
            i = self.columns.index(name)
        except ValueError:
            raise TableError(f"{self.source}: no column '{name}'") from None
        return [r[i] for r in self.rows]

    def by_name(self):
        return {name: [r[i] for r in self.rows] for i, name in enumerate(self.columns)}

    def array(self):
        import numpy as np

        return np.array(self.rows, dtype=float).reshape(-1, len(self.columns))

    def arrays(self):
        data = self.array()
        return {name: data[:, i] for i, name in enumerate(self.columns)}


def read_table(path):
    """Reads a wbmo table; raises TableError on a malformed one (OSError if it cannot be read)."""
    source = str(path)
    meta, columns, rows = {}, None, []
    with open(path, newline="") as f:
        for lineno, line in enumerate(f, start=1):
            s = line.strip(_BLANK + "\n")
            if not s:
                continue
            where = f"{source}:{lineno}"
            if s.startswith("#"):
                if columns is not None:
                    raise TableError(f"{where}: metadata line after the header")
                key, colon, value = s[1:].partition(":")
                if colon:  # the first of a repeated key counts, as in Table::Meta
                    meta.setdefault(key.strip(_BLANK), value.strip(_BLANK))
                continue
            if columns is None:
                columns = _split(s)
                for i, name in enumerate(columns):
                    if not name:
                        raise TableError(f"{where}: empty column name in header")
                    if name in columns[:i]:
                        raise TableError(f"{where}: column {i + 1} ('{name}') repeats column "
                                         f"{columns.index(name) + 1}")
                continue
            items = _split(s)
            if len(items) != len(columns):
                raise TableError(f"{where}: expected {len(columns)} values, got {len(items)}")
            row = []
            for name, x in zip(columns, items):
                try:
                    row.append(float(x))
                except ValueError:
                    msg = f"{where}: column '{name}': expected a number, got '{x}'"
                    raise TableError(msg) from None
            rows.append(row)
    if columns is None:
        raise TableError(f"{source}: no header line (file empty or truncated)")
    return Table(source, meta, columns, rows)

