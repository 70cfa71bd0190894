"""Plotly plumbing shared by the dashboard's figures and the paper's figures.

Figures are assembled as plain plotly.js dicts with float32 arrays packed base64 (as plotly
does) and serialised once (:class:`PrebuiltFigure`): plotly's validation of ~10 traces costs
10–30 ms per update, this well under 1 ms.
"""

from __future__ import annotations

import base64
import json
from typing import Any

import numpy as np
import plotly.graph_objects as go
from numpy.typing import ArrayLike, NDArray

__all__ = ["PrebuiltFigure", "f32", "message_annotation", "placeholder_figure"]

_DTYPES = {"f4": "f4", "f8": "f8", "i4": "i4", "u1": "u1"}


def f32(values: ArrayLike) -> NDArray[np.float32]:
    """``values`` as a contiguous float32 array (half the bytes on the wire)."""
    return np.ascontiguousarray(np.asarray(values, dtype=np.float32))


def _encode(obj: Any) -> Any:
    """Numpy arrays → plotly.js typed-array specs (base64), recursively."""
    if isinstance(obj, np.ndarray):
        data = np.ascontiguousarray(obj)
        return {
            "dtype": _DTYPES[data.dtype.str[1:]],
            "bdata": base64.b64encode(data.tobytes()).decode(),
        }
    if isinstance(obj, dict):
        return {k: _encode(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_encode(v) for v in obj]
    return obj


class PrebuiltFigure(go.Figure):
    """A ``go.Figure`` whose JSON is built directly from a dict, skipping validation.

    viser sends ``figure.to_json()``. The dict is the plotly.js figure schema; numpy arrays
    are packed base64 like plotly does. ``spec`` keeps the (encoded) dict for tests.
    """

    def __init__(self, spec: dict[str, Any]) -> None:
        super().__init__()
        self._spec = _encode(spec)
        self._json = json.dumps(self._spec, separators=(",", ":"), allow_nan=False)

    @property
    def spec(self) -> dict[str, Any]:
        """The figure as a plotly.js dict (arrays as typed-array specs)."""
        return dict(self._spec)

    def to_json(self, *args: Any, **kwargs: Any) -> str:
        """The figure's JSON (plotly.js schema)."""
        return self._json


def message_annotation(message: str) -> dict[str, Any]:
    """A grey plotly annotation with ``message`` in the middle of an empty plot."""
    return {
        "text": message,
        "xref": "paper",
        "yref": "paper",
        "x": 0.5,
        "y": 0.5,
        "showarrow": False,
        "font": {"size": 12, "color": "#888"},
    }


def placeholder_figure(meta: dict[str, Any], message: str) -> PrebuiltFigure:
    """An empty figure with ``message`` in its middle and ``layout.meta = meta``."""
    return PrebuiltFigure(
        {
            "data": [],
            "layout": {
                "meta": meta,
                "xaxis": {"visible": False},
                "yaxis": {"visible": False},
                "paper_bgcolor": "white",
                "plot_bgcolor": "white",
                "margin": {"l": 10, "r": 10, "t": 10, "b": 10, "autoexpand": False},
                "annotations": [message_annotation(message)],
            },
        }
    )
