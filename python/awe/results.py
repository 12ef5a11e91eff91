"""The results of :func:`awe.run`, :func:`awe.study` and :func:`awe.compare`
as objects a pandas user reads: each is the dict it always was (the report
of ``awe study`` / ``awe compare``, ``result["scenarios"]`` and
``json.dumps(result)`` keep working) with its tables as DataFrames on top,
every 95 % interval as two columns ``ci_lo`` / ``ci_hi``, and an HTML
summary for notebooks."""

from __future__ import annotations

import html
import json
from typing import Any, Dict, Iterable, List, Mapping, Optional, Tuple

__all__ = ["RunResult", "StudyResult", "CompareResult", "table", "TRAJECTORY_COLUMNS"]

#: Columns of the trajectory, as ``awe run --trajectory`` writes them.
TRAJECTORY_COLUMNS = ("k", "time", "altitude_m", "move_km", "wind_m_s", "p1_kw", "p2_kw", "p3_kw", "net_kw")
#: Columns the trajectory has besides under an export limit (METHOD.md 14), as
#: ``awe run --trajectory`` writes them: the cap of the interval (NaN for
#: none; the CLI leaves the field empty) and the curtailed power ``P_gen - p1``.
CAP_COLUMNS = ("cap_kw", "p1_curtailed_kw")

#: Pairs of a report split into two columns: name -> (low column, high column).
_PAIRS = {"ci95": ("ci_lo", "ci_hi"), "band": ("band_lo", "band_hi")}


def _number(x: Any) -> float:
    return float("nan") if x is None else float(x)


def _flat(row: Mapping[str, Any]) -> Dict[str, Any]:
    """One report row with its pairs (``ci95``, ``band``) as two columns (NaN
    where the report has none) and None as NaN in number columns."""
    out: Dict[str, Any] = {}
    for k, v in row.items():
        if k in _PAIRS:
            lo, hi = _PAIRS[k]
            out[lo], out[hi] = (_number(v[0]), _number(v[1])) if v is not None else (float("nan"), float("nan"))
        else:
            out[k] = v
    return out


def table(rows: Iterable[Mapping[str, Any]], index: Optional[str] = None) -> Any:
    """Report rows (dicts) as a DataFrame, each interval as ``ci_lo``/``ci_hi``.

    Parameters
    ----------
    rows : iterable of dict
        The rows.
    index : str, optional
        A column to index by.

    Returns
    -------
    pandas.DataFrame
    """
    import pandas

    frame = pandas.DataFrame([_flat(r) for r in rows])
    if index is not None and index in frame.columns:
        frame = frame.set_index(index)
    return frame


def _html_table(frame: Any) -> str:
    return frame.to_html(float_format=lambda x: f"{x:.4g}", na_rep="", border=0)


class _Report(dict):
    """A report dict with its tables: the base of the result objects."""

    #: (title, attribute, columns or None for all) of the tables the HTML summary shows.
    _shown: Tuple[Tuple[str, str, Optional[Tuple[str, ...]]], ...] = ()

    @property
    def report(self) -> Dict[str, Any]:
        """The report as a plain dict (what the command line writes as JSON)."""
        return dict(self)

    def to_json(self, path: Any = None, indent: Optional[int] = 2) -> str:
        """The report as JSON text (as the command line writes it); written to `path` if given.

        Parameters
        ----------
        path : str or os.PathLike, optional
            A file to write.
        indent : int or None
            Indentation (None: one line).

        Returns
        -------
        str
            The JSON text.
        """
        text = json.dumps(self.report, indent=indent) + "\n"
        if path is not None:
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
        return text

    def _heading(self) -> str:
        return type(self).__name__

    def _repr_html_(self) -> str:
        parts = [f"<h4>{html.escape(self._heading())}</h4>"]
        for title, attr, columns in self._shown:
            frame = getattr(self, attr)
            if columns is not None:
                frame = frame[[c for c in columns if c in frame.columns]]
            parts.append(f"<p><b>{html.escape(title)}</b></p>{_html_table(frame)}")
        return "\n".join(parts)


def _record_line(report: Mapping[str, Any]) -> str:
    rec = report.get("record") or {}
    path = rec.get("path", report.get("source", "?"))
    ev = report.get("evaluation") or {}
    return f"{path}: {ev.get('test_intervals', '?')} evaluated intervals"


class _Findings(_Report):
    """A study's report, with its findings table."""

    @property
    def findings(self) -> Any:
        """The findings with their verdicts (a study's, or the two of a
        study of several forecasts), one row each."""
        return table(self["findings"])


class StudyResult(_Findings):
    """The study of :func:`awe.study`: the dict of ``study.json``, with its tables.

    Attributes
    ----------
    scenarios : pandas.DataFrame
        One row per scenario (sensor, objective, alpha, metrics, ci_lo, ci_hi).
    baselines : pandas.DataFrame
        One row per baseline, indexed by its name.
    ucb_sweep : pandas.DataFrame
        The UCB alpha sweep: sensor, alpha, mean_power_kw, ci_lo, ci_hi.
    findings : pandas.DataFrame
        The paper's claims: claim, measured, verdict, holds, basis, band_lo,
        band_hi, value, ci_lo, ci_hi, ...
    fitted : dict or None
        The shear or gpkf forecast's fitted values (``evaluation.fitted``).
    report : dict
        The plain dict of ``study.json``.
    """

    _shown = (
        ("Findings", "findings", ("claim", "verdict", "basis", "measured")),
        ("Scenarios", "scenarios", None),
        ("Baselines", "baselines", None),
    )

    @property
    def scenarios(self) -> Any:
        return table(self["scenarios"])

    @property
    def baselines(self) -> Any:
        rows = [{"baseline": name, **b} for name, b in self["baselines"].items() if b is not None]
        return table(rows, index="baseline")

    @property
    def ucb_sweep(self) -> Any:
        return table(self["ucb_sweep"])


    @property
    def fitted(self) -> Optional[Dict[str, Any]]:
        """The shear or gpkf forecast's values the study's runs shared (the
        dict of :func:`awe.fit_forecast`), None for persistence and memory."""
        return (self.get("evaluation") or {}).get("fitted")

    def _heading(self) -> str:
        return f"awe study, planner {self.get('planner')}; {_record_line(self)}"

    def __repr__(self) -> str:
        return f"StudyResult({_record_line(self)}; {len(self['scenarios'])} scenarios, {len(self['findings'])} findings)"


class ForecastStudyResult(_Findings):
    """The study of several forecasts of :func:`awe.study` with
    ``forecasts=`` (METHOD.md 13.4): the dict ``awe study --forecasts``
    writes to ``study.json``, with its tables.

    Attributes
    ----------
    comparison : pandas.DataFrame
        Per sensor and forecast, the best strategy: sensor, forecast,
        strategy, mean_power_kw, ci_lo, ci_hi.
    findings : pandas.DataFrame
        The two claims beyond the paper, as :attr:`StudyResult.findings`.
    skill : pandas.DataFrame
        Forecast skill (13.3) per scenario and lead: forecast, sensor,
        objective, alpha, lead, scored, rmse, crps (m/s; NaN where no
        forecast of that lead was scored).
    studies : list of StudyResult
        Each model's study, in the order of ``forecasts``.
    fitted : dict
        Forecast name -> its fitted values (None for persistence).
    """

    _shown = (
        ("Findings", "findings", ("claim", "verdict", "basis", "measured")),
        ("Comparison", "comparison", None),
    )

    @property
    def comparison(self) -> Any:
        return table({"sensor": c["sensor"], **m} for c in self["comparison"] for m in c["models"])

    @property
    def skill(self) -> Any:
        rows = []
        for scenario in self["skill"]:
            head = {k: v for k, v in scenario.items() if k != "leads"}
            for lead in scenario["leads"]:
                rows.append({**head, **lead, "rmse": _number(lead["rmse"]), "crps": _number(lead["crps"])})
        return table(rows)

    @property
    def studies(self) -> List["StudyResult"]:
        return [StudyResult(s) for s in self["studies"]]

    @property
    def fitted(self) -> Dict[str, Optional[Dict[str, Any]]]:
        return {m: s.fitted for m, s in zip(self["forecasts"], self.studies)}

    def _heading(self) -> str:
        return f"awe study --forecasts {','.join(self['forecasts'])}; {_record_line(self['studies'][0])}"

    def __repr__(self) -> str:
        return f"ForecastStudyResult({', '.join(self['forecasts'])}; {len(self['comparison'])} sensors)"


class CompareResult(_Report):
    """The planner comparison of :func:`awe.compare`: the dict of ``compare.json``, with its table.

    Attributes
    ----------
    rows : pandas.DataFrame
        One row per sensor and planner (mean power, ratio, gaps, timings, ci_lo, ci_hi).
    report : dict
        The plain dict of ``compare.json``.
    """

    _shown = (("Planners", "rows", None),)

    @property
    def rows(self) -> Any:
        return table(self["rows"])

    def _heading(self) -> str:
        return f"awe compare; {_record_line(self)}"

    def __repr__(self) -> str:
        return f"CompareResult({_record_line(self)}; {len(self['rows'])} rows)"


class RunResult(dict):
    """One run of :func:`awe.run`: the dict of before (``result["metrics"]``)
    with attributes.

    Attributes
    ----------
    label : str
        What flew (``"multiple ucb@0.6"``, ``"omniscient"``).
    trajectory : pandas.DataFrame
        One row per evaluated interval, the columns of ``awe run
        --trajectory``; ``time`` is the interval's start, datetime64 in UTC
        (a record in plain seconds counts from 1970-01-01).
    metrics : dict
        mean_power_kw, p1_kw, p2_kw, p3_kw, ratio, travel_km, moves.
    ci95 : tuple of float or None
        The 95 % interval of the mean power (kW).
    """

    @property
    def label(self) -> str:
        return self["label"]

    @property
    def trajectory(self) -> Any:
        return self["trajectory"]

    @property
    def metrics(self) -> Dict[str, Any]:
        return self["metrics"]

    @property
    def ci95(self) -> Optional[Tuple[float, float]]:
        return self["ci95"]

    def __repr__(self) -> str:
        m = self["metrics"]
        return f"RunResult({self['label']}: {m['mean_power_kw']:.4g} kW over {len(self['trajectory'])} intervals)"

    def _repr_html_(self) -> str:
        lo, hi = self["ci95"] or (float("nan"), float("nan"))
        metrics = table([{**self["metrics"], "ci95": (lo, hi)}])
        return f"<h4>awe run: {html.escape(self['label'])}</h4>{_html_table(metrics)}"


def trajectory_frame(columns: Mapping[str, Any]) -> Any:
    """The trajectory columns of the extension (``time`` in seconds) as a
    DataFrame with ``time`` in UTC datetimes."""
    import pandas

    names = list(TRAJECTORY_COLUMNS) + [c for c in CAP_COLUMNS if c in columns]
    data: Dict[str, Any] = {c: columns[c] for c in names}
    data["time"] = pandas.to_datetime(columns["time"], unit="s", utc=True)
    return pandas.DataFrame(data, columns=names)

