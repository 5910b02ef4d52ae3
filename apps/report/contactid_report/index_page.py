"""index.html: every figure with links to its SVG and CSV, the parameter table
(value, std, source, and the truth when known), the segmentation summary and
the notes. Only relative links, so the folder can be moved, zipped or opened
straight from the file system.
"""

import html
import math

from .csv_out import write_csv
from .style import MM_PER_M

CAPTIONS = {
    "segmentation": "Segmentation (paper Fig. 9): tool position over time under the state of "
    "every sample; the label column beneath, when the input has one, and where they disagree.",
    "acceptance": "Acceptance test (paper Fig. 3): each contact model's window fit over time: "
    "R&sup2; and condition number against the paper's thresholds (dashed), residual std in "
    "noise stds against 1 (dotted), and the windows each model was accepted in.",
    "estimates": "Estimates over time (paper Figs. 6 and 10): per-window estimates with "
    "&plusmn;2 std, each state's whole-segment estimate (thick), the final value with "
    "&plusmn;2 std (grey), the truth (dashed) when known.",
    "hole": "Hole (paper Figs. 7 and 11): rim points with &plusmn;2 std, the fitted circle, its "
    "centre with the 95% ellipse (magnified beside it), the truth circle (dashed) when known.",
}

STYLE = """
body { font-family: "DejaVu Sans", sans-serif; margin: 1.5em auto; max-width: 1300px; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.7em; text-align: right; }
th { background: #eee; } td.name, td.text { text-align: left; font-family: monospace; }
figure { margin: 1.5em 0; } img { max-width: 100%; border: 1px solid #ddd; }
figcaption { color: #333; margin-top: 0.3em; } .links { font-size: 90%; }
"""


def parameter_rows(inputs):
    """[name, value_mm, std_mm, source, truth_mm, error_over_std] for every task parameter."""
    rows = []
    for name in inputs.task.parameters:
        p = inputs.result["parameters"].get(name)
        truth = (inputs.truth or {}).get(name)
        value = p["value"] * MM_PER_M if p else None
        std = p["std"] * MM_PER_M if p and p.get("std") is not None else None
        truth_mm = truth * MM_PER_M if truth is not None else None
        z = (value - truth_mm) / std if None not in (value, std, truth_mm) and std > 0 else None
        rows.append([name, value, std, p["source"] if p else "not identified", truth_mm, z])
    return rows


def _number(v, digits):
    return "" if v is None or not math.isfinite(v) else f"{v:.{digits}f}"


def _parameter_table(rows, with_truth):
    head = "<tr><th>parameter</th><th>value [mm]</th><th>std [mm]</th><th>source</th>"
    head += "<th>truth [mm]</th><th>(value - truth) / std</th></tr>" if with_truth else "</tr>"
    body = []
    for name, value, std, source, truth, z in rows:
        cells = [f'<td class="name">{html.escape(name)}</td>', f"<td>{_number(value, 5)}</td>",
                 f"<td>{_number(std, 5)}</td>", f'<td class="text">{html.escape(source)}</td>']
        if with_truth:
            cells += [f"<td>{_number(truth, 5)}</td>", f"<td>{_number(z, 2)}</td>"]
        body.append("<tr>" + "".join(cells) + "</tr>")
    return "<table>\n" + head + "\n" + "\n".join(body) + "\n</table>"


def _segmentation_summary(result):
    seg, agreement = result.get("segmentation"), result.get("agreement")
    run = result.get("run") or {}
    items = [f"segmentation: <b>{html.escape(str(run.get('segmentation', '?')))}</b>"]
    if seg:
        noise = seg.get("noise") or {}
        items.append(
            f"method {html.escape(str(seg.get('method')))}, {len(seg.get('iterations') or [])} "
            f"round(s), {'converged' if seg.get('converged') else 'not converged'}; pose noise "
            f"{noise.get('position_std', float('nan')) * MM_PER_M:.4g} mm, "
            f"{math.degrees(noise.get('orientation_std', float('nan'))):.4g} deg "
            f"({'estimated from the data' if noise.get('estimated') else 'from the task'})")
    if agreement:
        items.append(
            f"agreement with the label column: {100 * agreement['per_sample']:.2f}% of "
            f"{agreement['samples']} samples, {100 * agreement['per_sample_in_contact']:.2f}% of "
            "those labelled a contact state")
    return "<ul>" + "".join(f"<li>{i}</li>" for i in items) + "</ul>"


def write(inputs, figures, directory):
    """figures: [(stem, {png, svg, csv})] in page order; returns the page's file name."""
    rows = parameter_rows(inputs)
    table_csv = write_csv(directory / "parameters.csv",
                          ["parameter", "value_mm", "std_mm", "source", "truth_mm",
                           "error_over_std"], rows)
    run = inputs.result.get("run") or {}
    files = ", ".join(html.escape(str(i.get("file"))) for i in run.get("inputs") or [])
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>contactid report: {html.escape(inputs.task.name)}</title>",
        f"<style>{STYLE}</style></head><body>",
        f"<h1>contactid report: task {html.escape(inputs.task.name)}</h1>",
        f"<p>task {html.escape(str(run.get('task', inputs.task.path)))}; input(s) {files}</p>",
        "<h2>Parameters</h2>",
        _parameter_table(rows, inputs.truth is not None),
        f'<p class="links">table as <a href="{table_csv}">{table_csv}</a></p>',
        _segmentation_summary(inputs.result),
    ]
    notes = inputs.result.get("notes") or []
    if notes:
        parts.append("<h2>Notes</h2><ul>" +
                     "".join(f"<li>{html.escape(n)}</li>" for n in notes) + "</ul>")
    for stem, f in figures:
        parts.append(
            f'<figure id="{stem}"><h2>{stem.capitalize()}</h2>'
            f'<a href="{f["svg"]}"><img src="{f["png"]}" alt="{stem} figure"></a>'
            f"<figcaption>{CAPTIONS[stem]}</figcaption>"
            f'<p class="links">SVG: <a href="{f["svg"]}">{f["svg"]}</a> &middot; data drawn: '
            f'<a href="{f["csv"]}">{f["csv"]}</a></p></figure>')
    parts.append("</body></html>\n")
    (directory / "index.html").write_text("\n".join(parts), encoding="utf-8")
    return "index.html"
