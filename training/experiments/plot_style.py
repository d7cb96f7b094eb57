"""What every experiment figure shares: matplotlib headless (Agg), the results and jobs
they draw from, and how a figure is titled and saved (:mod:`.plots`, :mod:`.cluster_plots`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

Results = dict[str, Any]
Jobs = dict[str, list[dict[str, Any]]]


def _save(fig, path: Path, title: str) -> Path:
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
