"""Frames, figures, reports and views built from soccerlog logs.

``analysis.open_dataset(DIR)`` gives a directory of logs as polars frames (``analysis.dataset``);
``analysis.tables`` computes tables from them. The four names below are imported from ``analysis.dataset``
(and so polars) when first asked for: ``soccerlog view`` uses ``analysis.view`` without loading polars.
"""

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from analysis.dataset import Dataset, DatasetError, DatasetWarning, open_dataset

__all__ = ["Dataset", "DatasetError", "DatasetWarning", "open_dataset"]


def __getattr__(name: str) -> object:
    if name in __all__:
        from analysis import dataset

        return getattr(dataset, name)
    raise AttributeError(f"module 'analysis' has no attribute {name!r}")
