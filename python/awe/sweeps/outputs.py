"""What a sweep writes: each finished task's Parquet file (atomically, so a
rerun resumes), the summary (Parquet and CSV, with the claims' verdicts of a
study sweep), the remote-vs-multiple figure and the self-contained
``summary.html``; a write that fails is one :class:`OutputError`."""

from __future__ import annotations

import json
import math
import os
import secrets
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from .._awe import Params
from .spec import Spec
from .tasks import FINDING_COLUMNS, RESULT_COLUMNS, Failure, Task, _version

__all__ = ["OutputError", "write_figure", "write_page"]


def _schema(spec: Spec) -> Any:
    """The summary's columns: identity, swept keys (typed by their values), results."""
    import pyarrow as pa

    fields = [pa.field("task", pa.string()), pa.field("record", pa.string()), pa.field("record_sha256", pa.string())]
    for k, values in spec.grid:
        fields.append(pa.field(k, pa.array(list(values)).type))
    fields += [pa.field(c, pa.string()) for c in ("kind", "sensor", "objective")]
    fields += [pa.field(c, pa.float64()) for c in RESULT_COLUMNS[3:11]]
    fields += [pa.field("moves", pa.int64()), pa.field("ci_lo", pa.float64()), pa.field("ci_hi", pa.float64())]
    fields += [pa.field(c, pa.string()) for c in _finding_columns(spec)]
    return pa.schema(fields)


def _finding_columns(spec: Spec) -> Tuple[str, ...]:
    """The claims' verdict columns: a study sweep's (a scenarios sweep has no findings)."""
    return FINDING_COLUMNS if spec.what == "study" else ()


def _rows_of(task: Task, results: Sequence[Mapping[str, Any]]) -> List[Dict[str, Any]]:
    head = {"task": task.id, "record": task.record, "record_sha256": task.record_sha256, **task.point}
    return [{**head, **{c: r.get(c) for c in RESULT_COLUMNS + FINDING_COLUMNS}} for r in results]


def _task_file(out: Path, task: Task) -> Path:
    return out / "tasks" / f"{task.key}.parquet"


class OutputError(OSError):
    """An output file or directory of the sweep could not be written (disk
    full, no permission, a path under a file): names the path and the
    system's reason. The files already written are kept, so a rerun resumes."""

    def __init__(self, path: Union[str, os.PathLike], error: OSError) -> None:
        self.path = str(path)
        self.reason = error.strerror or str(error)
        super().__init__(error.errno, self.reason, self.path)

    def __str__(self) -> str:
        return f"cannot write {self.path}: {self.reason}"


def _make_dir(path: Path) -> None:
    """`path` and its parents, or an :class:`OutputError`."""
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise OutputError(path, e) from None


def _write_atomic(path: Path, write: Any) -> None:
    """Writes through `write(tmp_path)` to a new temporary name beside `path`,
    then renames. The file is created as any other (the umask sets its mode),
    and any failure to write becomes an :class:`OutputError`."""
    _make_dir(path.parent)
    while True:
        tmp = str(path.parent / f".{path.name}.{secrets.token_hex(6)}.tmp")
        try:
            os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
            break
        except FileExistsError:
            continue
        except OSError as e:
            raise OutputError(path, e) from None
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException as e:
        if os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(e, OSError):
            raise OutputError(path, e) from None
        raise


def _save_task(out: Path, spec: Spec, task: Task, result: Mapping[str, Any]) -> None:
    """One finished task's Parquet file, its identity and report in the file's metadata."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    meta = {
        "awe.key": task.key,
        "awe.version": _version(),
        "awe.params": json.dumps(Params(**task.params).to_dict()),
        "awe.options": json.dumps(task.options),
        "awe.what": task.what,
        "awe.report": result["report"],
    }
    table = pa.Table.from_pylist(_rows_of(task, result["rows"]), schema=_schema(spec)).replace_schema_metadata(meta)
    _write_atomic(_task_file(out, task), lambda tmp: pq.write_table(table, tmp))


def _summary(out: Path, spec: Spec, tasks: Sequence[Task], failed: set) -> Any:
    """The summary table from the finished tasks' files, in task order."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    schema = _schema(spec)
    rows: List[Dict[str, Any]] = []
    for task in tasks:
        path = _task_file(out, task)
        if task.id in failed or not path.exists():
            continue
        # The results of the file; the identity and swept keys of this spec's task.
        done = pq.read_table(path)
        results = done.select([c for c in RESULT_COLUMNS + _finding_columns(spec) if c in done.column_names]).to_pylist()
        rows.extend(_rows_of(task, results))
    return pa.Table.from_pylist(rows, schema=schema)


def _csv_cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v)  # shortest text that parses back to the same float
    return str(v)


def _write_summary(out: Path, table: Any) -> None:
    import csv
    import io

    import pyarrow.parquet as pq

    _write_atomic(out / "summary.parquet", lambda tmp: pq.write_table(table, tmp))
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(table.column_names)
    for row in table.to_pylist():
        w.writerow([_csv_cell(row[c]) for c in table.column_names])
    _write_atomic(out / "summary.csv", lambda tmp: Path(tmp).write_text(buf.getvalue()))


def _gain_pair(table: Any) -> Optional[Tuple[str, Optional[float]]]:
    """The (objective, alpha) that remote and multiple share, expected energy
    first; None when no objective has both."""
    rows = [r for r in table.to_pylist() if r["kind"] == "scenario"]
    runs = {(r["sensor"], r["objective"], r["alpha"]) for r in rows}
    shared = sorted({(o, a) for s, o, a in runs if s == "remote" and ("multiple", o, a) in runs},
                    key=lambda oa: (oa[0] != "expected_energy", oa[0], oa[1] or 0.0))
    return shared[0] if shared else None


def write_figure(out: Path, spec: Spec, table: Any) -> Optional[Path]:
    """The remote-vs-multiple gain (%) over the first two swept keys, averaged
    over records and the other keys: a map for two keys, a curve for one, a bar
    for none. None (no figure) without matplotlib or without a remote and a
    multiple run of the same objective.

    Parameters
    ----------
    out : Path
        The output directory (the figure is ``remote_vs_multiple.svg``).
    spec : Spec
        The spec (its swept keys).
    table : pyarrow.Table
        The summary.

    Returns
    -------
    Path or None
        The figure written.
    """
    pair = _gain_pair(table)
    if pair is None:
        return None
    objective, alpha = pair
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    keys = list(spec.swept[:2])
    power: Dict[Tuple[str, str], Dict[str, float]] = {}
    for r in table.to_pylist():
        if r["kind"] == "scenario" and r["objective"] == objective and r["alpha"] == alpha:
            power.setdefault((r["task"], r["record"]), {})[r["sensor"]] = r["mean_power_kw"]
    point_of = {(r["task"], r["record"]): tuple(r[k] for k in keys) for r in table.to_pylist()}
    gains: Dict[Tuple[Any, ...], List[float]] = {}
    for t, p in power.items():
        if "remote" in p and "multiple" in p and p["multiple"] != 0:
            gains.setdefault(point_of[t], []).append(100.0 * (p["remote"] / p["multiple"] - 1.0))
    if not gains:
        return None
    mean = {k: sum(v) / len(v) for k, v in gains.items()}
    label = objective.replace("_", " ") + (f" (alpha {alpha:g})" if alpha is not None else "")
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    if len(keys) == 2:
        xs = [v for v in dict(spec.grid)[keys[0]]]
        ys = [v for v in dict(spec.grid)[keys[1]]]
        z = [[mean.get((x, y), math.nan) for x in xs] for y in ys]
        im = ax.imshow(z, origin="lower", aspect="auto", cmap="viridis")
        ax.set_xticks(range(len(xs)), [_tick(keys[0], x) for x in xs])
        ax.set_yticks(range(len(ys)), [_tick(keys[1], y) for y in ys])
        for j, row in enumerate(z):
            for i, v in enumerate(row):
                if math.isfinite(v):
                    # matplotlib's stubs type Norm.__call__ for arrays only; it takes a scalar too.
                    colour = im.cmap(im.norm(v))  # type: ignore[arg-type]
                    ax.text(i, j, f"{v:.2f}", ha="center", va="center", color=_text_on(colour), fontsize=9)
        ax.set_xlabel(_key_label(keys[0]))
        ax.set_ylabel(_key_label(keys[1]))
        fig.colorbar(im, ax=ax, label="gain of remote over multiple (%)")
    elif len(keys) == 1:
        xs = [v for v in dict(spec.grid)[keys[0]]]
        ax.plot([_tick(keys[0], x) for x in xs], [mean.get((x,), math.nan) for x in xs], "o-")
        ax.set_xlabel(_key_label(keys[0]))
        ax.set_ylabel("gain of remote over multiple (%)")
    else:
        ax.bar(["remote vs multiple"], [mean[()]])
        ax.set_ylabel("gain (%)")
    ax.set_title(f"Mean net power, remote vs multiple, {label}\n(mean over records and other swept keys)", fontsize=9)
    fig.tight_layout()
    path = out / "remote_vs_multiple.svg"
    _write_atomic(path, lambda tmp: fig.savefig(tmp, format="svg"))
    plt.close(fig)
    return path


#: Units of the keys a sweep may vary, for the figure's and the page's labels.
_UNITS = {
    "h_min": "m", "h_max": "m", "h_start": "m", "r_max": "km/min", "tau_s": "s", "horizon": "intervals",
    "v_r": "m/s", "v_cap": "m/s", "k1": "kW s^3/m^3", "k2": "kW s^2/m^2", "k3": "kW s^2/(m^2 km)",
    "train_days": "days", "bootstrap": "resamples",
}


def _tick(key: str, value: Any) -> str:
    """A swept value as a tick label: a power table by its file name (its
    absolute path would crowd out the axes; ``""``, no table, as ``paper``),
    anything else as it is."""
    if key == "power_table" and value == "":
        return "paper"
    return os.path.basename(str(value)) if key == "power_table" and value is not None else str(value)


def _key_label(key: str) -> str:
    """A swept key with its unit, e.g. ``r_max (km/min)``."""
    return f"{key} ({_UNITS[key]})" if key in _UNITS else key


def _text_on(rgba: Any) -> str:
    """Black or white text, whichever contrasts more with the colour ``rgba``
    (WCAG 2 relative luminance; the two are equal at about 0.179)."""
    lin = [c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4 for c in rgba[:3]]
    return "k" if 0.2126 * lin[0] + 0.7152 * lin[1] + 0.0722 * lin[2] > 0.179 else "w"


def write_page(out: Path, spec: Spec, table: Any, figure: Optional[Path], failures: Sequence[Failure]) -> Path:
    """``summary.html``: the sweep on one self-contained page (nothing fetched;
    the figure inline as SVG): the spec, the figure, the summary table and the
    failures.

    Parameters
    ----------
    out : Path
        The output directory.
    spec : Spec
        The spec.
    table : pyarrow.Table
        The summary.
    figure : Path or None
        The figure written by :func:`write_figure`.
    failures : sequence of Failure
        The tasks that failed.

    Returns
    -------
    Path
        The page written.
    """
    from html import escape

    def cell(v: Any) -> str:
        if v is None:
            return "n/a"
        if isinstance(v, float):
            return f"{v:.4g}" if abs(v) < 1e-3 and v != 0 else f"{v:.3f}".rstrip("0").rstrip(".")
        return escape(str(v))

    cols = table.column_names
    rows = "\n".join(
        "<tr>" + "".join(f"<td>{cell(r[c])}</td>" for c in cols) + "</tr>" for r in table.to_pylist()
    )
    svg = ""
    if figure is not None and figure.exists():
        text = figure.read_text()
        svg = f"<figure>{text[text.find('<svg'):]}</figure>"
    grid = "\n".join(f"{_key_label(k)} = {list(v)}" for k, v in spec.grid) or "(no swept keys)"
    failed = "".join(f"<li>{escape(f.task)}: {escape(str(f.error))}</li>" for f in failures)
    head = "".join(f"<th>{escape(_key_label(c))}</th>" for c in cols)
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>awe sweep: {escape(str(out))}</title>
<style>body{{font-family:system-ui,sans-serif;max-width:1160px;margin:0 auto;padding:0 14px 40px}}
.wrap{{overflow-x:auto}}table{{border-collapse:collapse;font-size:.85em}}th,td{{padding:3px 6px;border-bottom:1px solid #e3e3e3;white-space:nowrap}}
th{{background:#f4f4f4;text-align:left}}figure svg{{max-width:100%;height:auto}}figure{{break-inside:avoid}}
pre{{background:#f6f6f6;padding:8px;overflow-x:auto}}@media print{{.wrap{{overflow:visible}}}}</style></head>
<body><h1>Sweep summary</h1><p>awe {escape(_version())}; {len(set(table.column("task").to_pylist()))} tasks in the summary,
{len(failures)} failed.</p>
<h2>Spec</h2><p>{escape(str(spec.source))}</p><pre>{escape(grid)}</pre>
<h2>Remote versus multiple</h2>{svg or "<p>No figure (no remote and multiple run of one objective).</p>"}
<h2>Summary</h2><div class="wrap"><table><tr>{head}</tr>
{rows}
</table></div>
{f"<h2>Failures</h2><ul>{failed}</ul>" if failed else ""}
</body></html>
"""
    path = out / "summary.html"
    _write_atomic(path, lambda tmp: Path(tmp).write_text(page))
    return path
