"""CLASS-format output files as {column name: numpy array}, the names taken from the last header
line that titles the columns as `N:name`. Needs only numpy; used by classy, pk_multipoles and the
figures."""
import re

import numpy as np

_TITLE = re.compile(r"(\d+):(.*?)(?=\s+\d+:|\s*$)")


def column_titles(path):
    """The names of the last header line that titles the columns, or None."""
    names = None
    with open(path) as f:
        for line in f:
            if not line.startswith("#"):
                break
            found = _TITLE.findall(line[1:])
            if found:
                names = [name.strip() for _, name in found]
    return names


def read_columns(path):
    """{name: column} in file order; ValueError when the file titles no columns."""
    names = column_titles(path)
    if names is None:
        raise ValueError("%s: no column titles (a CLASS file written with headers = yes?)" % path)
    data = np.loadtxt(path, comments="#", ndmin=2)
    return {name: data[:, i] for i, name in enumerate(names)}
