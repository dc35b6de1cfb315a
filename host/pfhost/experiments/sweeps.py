"""Every `pfhost sweep` by its name: the paper's figures, from this project's own model, RTL and synthesis."""
from __future__ import annotations

from .accuracy import ErrorVsN, StageSwap, StepsVsNoise
from .equivalence import RtlVsModel
from .hardware import FmaxVsK, LutsVsK, TimeVsK
from .robustness import Robustness
from .runner import Sweep

SWEEPS: dict[str, Sweep] = {s.name: s for s in (ErrorVsN(), StepsVsNoise(), TimeVsK(), LutsVsK(), FmaxVsK(),
                                                 RtlVsModel(), StageSwap(), Robustness())}
