"""Response-surface fitting, Design-Expert style: :func:`fit`, :func:`box_cox`, :func:`load_model`.

Modules: ``inputs`` (checking the data), ``modelspace`` (named spaces, alias
removal), ``ols`` (QR least squares), ``selection`` (backward/forward/stepwise,
AICc/BIC, hierarchy), ``anova`` (Type III ANOVA, lack of fit, fit statistics),
``diagnostics`` (per-run influence), ``summary`` (the sequential fit summary),
``boxcox``, ``result`` (:class:`FitResult`), ``fitting`` (the procedure).
"""

from rsm.fit.boxcox import BoxCoxResult, box_cox
from rsm.fit.fitting import fit, load_model
from rsm.fit.result import FitResult

__all__ = ["BoxCoxResult", "FitResult", "box_cox", "fit", "load_model"]
