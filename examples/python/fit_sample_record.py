"""Pitch damping from the sample forced-oscillation record: from its path, and from numpy
columns (how a record produced in Python is fitted without writing a file).

    python examples/python/fit_sample_record.py
"""

from pathlib import Path

import numpy as np

import dynstab

RECORD = Path(__file__).resolve().parents[1] / "data" / "forced-pitch.csv"

by_path = dynstab.fit_forced(RECORD, axis="pitch")
print(by_path)  # the CLI's table

# The same record as arrays: a mapping of the CSV's column names to 1-D arrays.
names = RECORD.read_text().splitlines()[0].split(",")
table = np.loadtxt(RECORD, delimiter=",", skiprows=1)
columns = {name: table[:, i] for i, name in enumerate(names)}
by_columns = dynstab.fit_forced(columns, axis="pitch")
assert by_columns.to_dict()["coefficients"] == by_path.to_dict()["coefficients"]
print("the fit of the arrays equals the fit of the file")
