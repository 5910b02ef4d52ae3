"""Reading what the report draws from: RESULT.json, SEG.csv, the pose inputs,
the task network and the truth JSON.

The estimator has already validated the pose files and the task; these
readers only check what the report relies on, so that a file that does not
belong to the run (a SEG.csv of another input, say) is refused with the file,
the line and the reason rather than drawn wrongly.
"""

import csv
import io
import json
from dataclasses import dataclass, field

import numpy as np
import yaml

from .errors import EXIT_CONFIG, ReportError

# The estimator writes times with 17 significant digits, so the SEG.csv time of
# a sample is the input's own double; this tolerance only absorbs inputs that
# were re-written with fewer digits.
TIME_MATCH_TOLERANCE_S = 1e-9


@dataclass
class Trajectory:
    """One pose input: times (s), tool positions (m), the label column if any."""

    path: str
    t: np.ndarray
    position: np.ndarray
    labels: list = None


@dataclass
class TaskNetwork:
    """What the figures need from the task YAML."""

    path: str
    name: str
    states: list  # [(state name, [contact names])] in file order
    parameters: list  # parameter names in file order
    method: str
    r2_threshold: float
    condition_limit: float
    circle_fit: dict = None  # {center_x, center_y, radius}: parameter names

    def contact_states(self):
        return [name for name, contacts in self.states if contacts]


@dataclass
class ReportInputs:
    result_path: str
    result: dict
    segmentation_path: str
    states: list  # per input: the SEG.csv state of every sample (None: not covered)
    trajectories: list
    task: TaskNetwork
    truth: dict = None  # parameter name -> value
    truth_path: str = None
    warnings: list = field(default_factory=list)


def read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        raise ReportError(path, 0, f"cannot open: {e.strerror}")
    except json.JSONDecodeError as e:
        raise ReportError(path, e.lineno, f"not valid JSON: {e.msg}")


def read_result(path):
    result = read_json(path)
    if not isinstance(result, dict) or not isinstance(result.get("parameters"), dict):
        raise ReportError(path, 0, 'no "parameters" object: not a contactid RESULT.json')
    for key in ("segments", "states"):
        if not isinstance(result.get(key), list):
            raise ReportError(path, 0, f'no "{key}" array: not a contactid RESULT.json')
    return result


def read_truth(path):
    truth = read_json(path)
    if not isinstance(truth, dict) or not isinstance(truth.get("parameters"), dict):
        raise ReportError(path, 0, 'no "parameters" object')
    return {k: float(v) for k, v in truth["parameters"].items() if isinstance(v, (int, float))}


def read_text(path):
    try:
        with open(path, encoding="utf-8-sig", newline="") as f:
            return f.read()
    except OSError as e:
        raise ReportError(path, 0, f"cannot open: {e.strerror}")


def _number(text, path, line, column):
    try:
        return float(text)
    except ValueError:
        raise ReportError(path, line, f"{column} '{text}' is not a number")


def _looks_like_csv(path, text):
    lower = path.lower()
    if lower.endswith(".csv"):
        return True
    if lower.endswith(".tum"):
        return False
    for line in text.splitlines():
        stripped = line.strip()
        if stripped and not stripped.startswith("#"):
            return "," in stripped
    return True


def _read_pose_csv(path, text):
    rows = csv.reader(io.StringIO(text))
    header, t, position, labels = None, [], [], []
    for line_number, row in enumerate(rows, start=1):
        if not row or all(not f.strip() for f in row):
            continue
        row = [f.strip() for f in row]
        if header is None:
            header = {name: i for i, name in enumerate(row)}
            missing = [c for c in ("t", "px", "py", "pz") if c not in header]
            if missing:
                raise ReportError(
                    path, line_number, f"no column {', '.join(missing)} in the header"
                )
            continue
        if len(row) != len(header):
            raise ReportError(
                path, line_number, f"{len(row)} fields where the header has {len(header)}"
            )
        t.append(_number(row[header["t"]], path, line_number, "t"))
        position.append(
            [_number(row[header[c]], path, line_number, c) for c in ("px", "py", "pz")]
        )
        if "label" in header:
            labels.append(row[header["label"]])
    return t, position, (labels if header and "label" in header else None)


def _read_pose_tum(path, text):
    t, position = [], []
    for line_number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        fields = stripped.split()
        if len(fields) != 8:
            raise ReportError(path, line_number, f"{len(fields)} fields where TUM has 8")
        t.append(_number(fields[0], path, line_number, "t"))
        position.append([_number(f, path, line_number, "position") for f in fields[1:4]])
    return t, position, None


def read_trajectory(path):
    """A pose CSV (t,px,py,pz,... [,label]) or TUM file, as the estimator reads it."""
    text = read_text(path)
    reader = _read_pose_csv if _looks_like_csv(path, text) else _read_pose_tum
    t, position, labels = reader(path, text)
    if not t:
        raise ReportError(path, 0, "no samples")
    return Trajectory(path, np.asarray(t, float), np.asarray(position, float), labels)


def _task_number(section, key, default, path):
    value = section.get(key, default)
    # YAML 1.1 (PyYAML) reads 1.0e4, without the exponent's sign, as text; the
    # estimator's YAML 1.2 reader takes it as a number, and so does this.
    try:
        if isinstance(value, bool):
            raise ValueError
        return float(value)
    except (TypeError, ValueError):
        raise ReportError(path, 0, f"segmentation.{key} '{value}' is not a number", EXIT_CONFIG)


def read_task(path):
    text = read_text(path)
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        raise ReportError(path, mark.line + 1 if mark else 0, f"not valid YAML: {e}", EXIT_CONFIG)
    if not isinstance(doc, dict) or not isinstance(doc.get("states"), dict):
        raise ReportError(path, 0, 'no "states" mapping: not a task network', EXIT_CONFIG)
    states = [
        (str(name), [str(c) for c in (contacts or [])]) for name, contacts in doc["states"].items()
    ]
    parameters = [str(p) for p in (doc.get("parameters") or {})]
    seg = doc.get("segmentation") or {}
    circle = ((doc.get("estimation") or {}).get("circle_fit")) or None
    if circle is not None:
        circle = {k: str(circle[k]) for k in ("center_x", "center_y", "radius") if k in circle}
    return TaskNetwork(
        path=path,
        name=str(doc.get("task", "")),
        states=states,
        parameters=parameters,
        method=str(seg.get("method", "likelihood")),
        r2_threshold=_task_number(seg, "r2_threshold", 0.99, path),
        condition_limit=_task_number(seg, "condition_limit", 1.0e4, path),
        circle_fit=circle,
    )


def read_segmentation(path, input_count):
    """SEG.csv rows per input: ([t], [state], [line]); `input` column when several inputs."""
    text = read_text(path)
    per_input = [([], [], []) for _ in range(input_count)]
    header = None
    for line_number, row in enumerate(csv.reader(io.StringIO(text)), start=1):
        if not row:
            continue
        row = [f.strip() for f in row]
        if header is None:
            header = {name: i for i, name in enumerate(row)}
            if "t" not in header or "state" not in header:
                raise ReportError(path, line_number, "header must have columns t and state")
            if input_count > 1 and "input" not in header:
                raise ReportError(
                    path, line_number, f"no input column, but the run has {input_count} inputs"
                )
            continue
        if len(row) != len(header):
            raise ReportError(
                path, line_number, f"{len(row)} fields where the header has {len(header)}"
            )
        k = 0
        if "input" in header:
            k = int(_number(row[header["input"]], path, line_number, "input"))
        if not 0 <= k < input_count:
            raise ReportError(
                path, line_number, f"input {k} but the run has {input_count} input(s)"
            )
        per_input[k][0].append(_number(row[header["t"]], path, line_number, "t"))
        per_input[k][1].append(row[header["state"]])
        per_input[k][2].append(line_number)
    if header is None:
        raise ReportError(path, 0, "empty: no header")
    return per_input


def states_per_sample(seg_rows, trajectory, seg_path):
    """The SEG.csv state of every sample of `trajectory` (None where SEG.csv has none)."""
    times, states, lines = seg_rows
    out = [None] * len(trajectory.t)
    for t, state, line in zip(times, states, lines):
        i = int(np.searchsorted(trajectory.t, t))
        candidates = [j for j in (i - 1, i) if 0 <= j < len(trajectory.t)]
        j = min(candidates, key=lambda j: abs(trajectory.t[j] - t)) if candidates else None
        if j is None or abs(trajectory.t[j] - t) > TIME_MATCH_TOLERANCE_S:
            raise ReportError(
                seg_path, line, f"t = {t!r} is not a sample time of {trajectory.path}"
            )
        out[j] = state
    return out


def load(args):
    result = read_result(args.result)
    task = read_task(args.task)
    trajectories = [read_trajectory(p) for p in args.input]
    inputs_in_result = (result.get("run") or {}).get("inputs") or []
    if inputs_in_result and len(inputs_in_result) != len(trajectories):
        raise ReportError(
            args.result,
            0,
            f"the run had {len(inputs_in_result)} input(s), {len(trajectories)} given with --input",
            2,
        )
    for k, (given, traj) in enumerate(zip(inputs_in_result, trajectories)):
        if given.get("samples") not in (None, len(traj.t)):
            raise ReportError(
                traj.path,
                0,
                f"{len(traj.t)} samples, but input {k} of {args.result} had {given['samples']}",
            )
    seg_rows = read_segmentation(args.segmentation, len(trajectories))
    states = [states_per_sample(r, tr, args.segmentation) for r, tr in zip(seg_rows, trajectories)]
    known = {name for name, _ in task.states}
    unknown = sorted({s for per in states for s in per if s is not None and s not in known})
    if unknown:
        raise ReportError(
            args.segmentation,
            0,
            f"state(s) {', '.join(unknown)} not in the task network {args.task} "
            f"(its states: {', '.join(n for n, _ in task.states)})",
        )
    truth = read_truth(args.truth) if args.truth else None
    return ReportInputs(
        result_path=args.result,
        result=result,
        segmentation_path=args.segmentation,
        states=states,
        trajectories=trajectories,
        task=task,
        truth=truth,
        truth_path=args.truth,
    )
