"""The contrastive explanation engine (paper §2.3 and §3): a typed Explanation (fact, foils, F_exp, f_exp, MSX)."""

from colav_explain.explain.api import Explanation, ask_run, explain, explain_plan, explain_run

__all__ = ["Explanation", "ask_run", "explain", "explain_plan", "explain_run"]
