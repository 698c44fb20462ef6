"""Frames, figures, reports and views built from soccerlog logs.

``analysis.open_dataset(DIR)`` gives a directory of logs as polars frames (``analysis.dataset``);
``analysis.tables`` computes tables from them.
"""

from analysis.dataset import Dataset, DatasetError, DatasetWarning, open_dataset

__all__ = ["Dataset", "DatasetError", "DatasetWarning", "open_dataset"]
