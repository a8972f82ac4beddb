"""The YAML and CSV outputs: result.yaml, gt.yaml, rendergt.yaml, coverage.yaml, generations.csv, frame_scores.csv.

Transforms in them are {params: [6], matrix_row_major: [16]} (framework/src/transform_file.cpp): T_world_model, the
mesh's frame to the robot's world, mm; params are C3VD's modelTransform (X-Y-Z Euler angles in radians,
R = Rz @ Ry @ Rx, then tx, ty, tz in mm). The readers turn each such node into a 4x4 numpy array.
"""
import csv
import os

import numpy as np
import yaml

from ._errors import fail
from .poses import rigidity_problem


def load_yaml(path):
    """The YAML file as Python data (PyYAML's safe loader); FormatError naming the file when it is not YAML."""
    path = os.fspath(path)
    if not os.path.isfile(path):
        fail(path, "no such file")
    with open(path, encoding="utf-8") as f:
        try:
            data = yaml.safe_load(f)
        except yaml.YAMLError as e:
            fail(path, f"not valid YAML: {e}")
    return data


def transform_from_params(params):
    """C3VD's modelTransform [alpha, beta, gamma (rad), tx, ty, tz (mm)] -> 4x4, R = Rz(gamma) Ry(beta) Rx(alpha)."""
    a, b, g, tx, ty, tz = (float(p) for p in params)
    Rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    Ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    Rz = np.array([[np.cos(g), -np.sin(g), 0], [np.sin(g), np.cos(g), 0], [0, 0, 1]])
    T = np.eye(4)
    T[:3, :3] = Rz @ Ry @ Rx
    T[:3, 3] = [tx, ty, tz]
    return T


def transform_from_node(node, path, key):
    """A {matrix_row_major: [16]} (preferred, as c3reg's reader) or {params: [6]} node -> rigid 4x4 float64."""
    if isinstance(node, dict) and "matrix_row_major" in node:
        values = node["matrix_row_major"]
        if not isinstance(values, list) or len(values) != 16:
            fail(path, f"{key}.matrix_row_major: expected 16 numbers")
        M = np.array(values, dtype=np.float64).reshape(4, 4)
    elif isinstance(node, dict) and "params" in node:
        if not isinstance(node["params"], list) or len(node["params"]) != 6:
            fail(path, f"{key}.params: expected 6 values")
        M = transform_from_params(node["params"])
    else:
        fail(path, f"{key}: expected matrix_row_major: [16 values] or params: [6 values]")
    problem = rigidity_problem(M)
    if problem:
        fail(path, f"{key}: not a rigid transform: {problem}")
    return M


def _with_matrices(data, path, keys):
    """Each of `keys` the dict has becomes a 4x4; its 6 params, when the node has them, go beside it under
    <name>_params (final_transform -> final_params, T_world_model -> T_world_model_params)."""
    for key in keys:
        if key not in data:
            continue
        node = data[key]
        if isinstance(node, dict) and isinstance(node.get("params"), list):
            stem = key[:-len("_transform")] if key.endswith("_transform") else key
            data[stem + "_params"] = np.array(node["params"], dtype=np.float64)
        data[key] = transform_from_node(node, path, key)


def read_transform(path, key):
    """One transform of a result.yaml / gt.yaml / rendergt.yaml (e.g. 'final_transform',
    'ground_truth_transform', 'T_world_model') -> 4x4 float64 T_world_model."""
    data = load_yaml(path)
    if not isinstance(data, dict) or key not in data:
        fail(path, f"has no '{key}' (expected {key}: {{matrix_row_major: [16 values]}} at the top level)")
    return transform_from_node(data[key], path, key)


def read_result(path):
    """result.yaml (c3reg register) -> dict, as the file holds it, except that final_transform and
    initial_transform are 4x4 float64 numpy arrays (T_world_model: mesh frame -> robot world, mm); their 6 params
    stay readable under final_params / initial_params. Other keys: loss_initial, loss_final, stages (one dict a
    stage), evaluations, generations, keyframes, verdict, uncertainty, frame_scores, config (resolved), seed,
    version, machine... A registration.refine result also has refinement: its hand_eye_X_row_major (16 values)
    and pose_start_time_s, with which final_transform holds in place of the config's X and offset."""
    data = load_yaml(path)
    if not isinstance(data, dict) or "final_transform" not in data:
        fail(path, "has no 'final_transform' (expected a c3reg result.yaml)")
    _with_matrices(data, path, ("final_transform", "initial_transform"))
    return data


def read_gt(path):
    """gt.yaml (c3reg synth sequence) -> dict; ground_truth_transform and initial_transform as 4x4 T_world_model,
    their params as ground_truth_params / initial_params, camera_poses_T_world_camera_row_major as camera_poses:
    (N, 4, 4) T_world_camera (camera -> robot world)."""
    data = load_yaml(path)
    if not isinstance(data, dict) or "ground_truth_transform" not in data:
        fail(path, "has no 'ground_truth_transform' (expected a c3reg gt.yaml)")
    _with_matrices(data, path, ("ground_truth_transform", "initial_transform"))
    rows = data.get("camera_poses_T_world_camera_row_major")
    if rows is not None:
        poses = np.array(rows, dtype=np.float64)
        if poses.ndim != 2 or poses.shape[1] != 16:
            fail(path, "camera_poses_T_world_camera_row_major: expected lists of 16 numbers")
        data["camera_poses"] = poses.reshape(-1, 4, 4)
    return data


def read_rendergt_record(path):
    """rendergt.yaml -> dict (status, settings, transform_source, config...) with T_world_model as a 4x4."""
    data = load_yaml(path)
    if not isinstance(data, dict) or "T_world_model" not in data:
        fail(path, "has no 'T_world_model' (expected a c3reg rendergt.yaml)")
    _with_matrices(data, path, ("T_world_model",))
    return data


def read_csv_columns(path, required=()):
    """A c3reg CSV (a header line, then numbers) -> dict column name -> float64 array, in the file's order."""
    path = os.fspath(path)
    if not os.path.isfile(path):
        fail(path, "no such file")
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows:
        fail(path, "empty (expected a header line)")
    header = rows[0]
    missing = [c for c in required if c not in header]
    if missing:
        fail(path, f"no column {', '.join(missing)} (the header is {','.join(header)})", 1)
    values = []
    for number, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(header):
            fail(path, f"expected {len(header)} values, found {len(row)}", number)
        try:
            values.append([float(x) for x in row])
        except ValueError:
            fail(path, f"expected {len(header)} numbers", number)
    table = np.array(values, dtype=np.float64).reshape(-1, len(header))
    return {name: table[:, i] for i, name in enumerate(header)}


GENERATIONS_COLUMNS = ("stage", "generation", "evaluations", "best_loss", "mean_loss", "sigma", "d_alpha_rad",
                       "d_beta_rad", "d_gamma_rad", "d_tx_mm", "d_ty_mm", "d_tz_mm")


def read_generations(path):
    """generations.csv -> dict of float64 columns: stage (1-based), generation, evaluations, best_loss, mean_loss,
    sigma, and d_* (rad, mm): the best point so far relative to its stage's centre (the previous stage's result)."""
    return read_csv_columns(path, GENERATIONS_COLUMNS)


FRAME_SHIFT_COLUMNS = ("shift_alpha", "shift_beta", "shift_gamma", "shift_tx", "shift_ty", "shift_tz")


def read_frame_scores(path):
    """frame_scores.csv -> dict: frame (int), loss (float, lower is better), is_keyframe and suspect (bool), and,
    in files that have them, shift (N x 6: where each frame's own loss puts its camera along alpha, beta, gamma,
    tx, ty, tz, in tolerances, clamped to +-2) and own_drop (how far its lowest probe falls below its loss, as a
    fraction of its steepest rise; suspect above 0.1)."""
    columns = read_csv_columns(path, ("frame", "loss", "is_keyframe", "suspect"))
    out = {"frame": columns["frame"].astype(np.int64), "loss": columns["loss"],
           "is_keyframe": columns["is_keyframe"] != 0, "suspect": columns["suspect"] != 0}
    if all(c in columns for c in FRAME_SHIFT_COLUMNS + ("own_drop",)):
        out["shift"] = np.stack([columns[c] for c in FRAME_SHIFT_COLUMNS], axis=1)
        out["own_drop"] = columns["own_drop"]
    return out
