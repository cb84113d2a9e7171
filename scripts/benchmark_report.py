#!/usr/bin/python3
"""Writes docs/BENCHMARKS.md and its plots from the outputs of scripts/benchmark.sh.

Input: the run manifest (one row per replay / peer / real-time / feature / memory run), the
machine description and the hand-written notes. Every number in the report comes from those
files; a missing or failed measurement is shown as such, never filled in.
Needs numpy and matplotlib (Debian's /usr/bin/python3).
"""
import argparse
import csv
import glob
import json
import os
import statistics
import time

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PEER_LABELS = {"peer_rgbd": "OpenCV RgbdOdometry", "peer_icp": "OpenCV RgbdICPOdometry",
               "peer_orbslam2": "ORB-SLAM2, no loop closing (recorded trajectory)"}
STAGE_ORDER = ["images", "detect.orb", "detect.gftt", "detect.censure", "detect.lsd", "describe.rbrief",
               "describe.lbd", "sizes", "extraction", "matching", "scoring", "motion", "cme", "keyframe", "map", "ba", "prepare",
               "odometry", "total"]
# Time per frame the targets hold `full` and `full_map` to (30 Hz with headroom): mean, p95 [ms].
FRAME_BUDGET_MS = (33.0, 50.0)


# --- trajectories: association, Umeyama SE(3), RPE (the rules of mmvo_eval, see src/eval/) -------

class Poses:
    def __init__(self, stamps, pos, rot, origin):
        self.t, self.pos, self.rot, self.origin = stamps, pos, rot, origin


def quat_to_rot(q):
    """(qx, qy, qz, qw) rows -> rotation matrices."""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    x, y, z, w = q.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1)], 1)


def read_tum(path, header_lines=0):
    """TUM trajectory; `# origin N` comments start a new origin (as mmvo_eval reads them)."""
    stamps, vals, origins, origin = [], [], [], 0
    with open(path) as f:
        for n, line in enumerate(f):
            if n < header_lines:
                continue
            s = line.strip()
            if not s:
                continue
            if s.startswith("#"):
                w = s[1:].split()
                if len(w) == 2 and w[0] == "origin":
                    origin = int(w[1])
                continue
            v = [float(x) for x in s.split()[:8]]
            stamps.append(v[0])
            vals.append(v[1:])
            origins.append(origin)
    if not vals:
        return Poses(np.zeros(0), np.zeros((0, 3)), np.zeros((0, 3, 3)), np.zeros(0, int))
    vals = np.array(vals)
    return Poses(np.array(stamps), vals[:, :3], quat_to_rot(vals[:, 3:7]), np.array(origins))


def ground_truth_of(seq_dir):
    if os.path.exists(os.path.join(seq_dir, "groundtruth.txt")):
        return read_tum(os.path.join(seq_dir, "groundtruth.txt"))
    if os.path.exists(os.path.join(seq_dir, "gt.txt")):
        return read_tum(os.path.join(seq_dir, "gt.txt"), header_lines=2)
    return None


def associate(a, b, max_diff=0.02):
    """One-to-one, smallest difference first (the TUM associate rule); returns {index a: index b}."""
    cand = []
    for i, t in enumerate(a):
        lo, hi = np.searchsorted(b, t - max_diff), np.searchsorted(b, t + max_diff, side="right")
        cand += [(abs(b[j] - t), i, j) for j in range(lo, hi) if abs(b[j] - t) <= max_diff]
    cand.sort()
    used_a, used_b, match = set(), set(), {}
    for _, i, j in cand:
        if i not in used_a and j not in used_b:
            used_a.add(i)
            used_b.add(j)
            match[i] = j
    return match


def umeyama_se3(src, dst):
    """R, t minimising |dst - (R src + t)|² (Umeyama 1991, no scale)."""
    mu_s, mu_d = src.mean(0), dst.mean(0)
    cov = (dst - mu_d).T @ (src - mu_s) / len(src)
    u, _, vt = np.linalg.svd(cov)
    d = np.eye(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:
        d[2, 2] = -1
    r = u @ d @ vt
    return r, mu_d - r @ mu_s


class Aligned:
    def __init__(self):
        self.segments, self.rpe = [], np.zeros(0)


def align_and_rpe(gt, est_path, delta_s=1.0):
    """Aligned positions per origin and the translational RPE of every Δ pair (evo convention)."""
    est = read_tum(est_path)
    res = Aligned()
    if len(est.t) == 0:
        return res
    match = associate(est.t, gt.t)
    idx = sorted(match)
    stamps_all = est.t[idx]
    tol = 0.5 * float(np.median(np.diff(stamps_all))) if len(idx) > 1 else 0.0
    errors = []
    for o in dict.fromkeys(est.origin[idx]):
        ks = [k for k in idx if est.origin[k] == o]
        if not ks:
            continue
        g = [match[k] for k in ks]
        P_pos, Q_pos = est.pos[ks], gt.pos[g]
        r, t = umeyama_se3(P_pos, Q_pos) if len(ks) >= 3 else (np.eye(3), Q_pos.mean(0) - P_pos.mean(0))
        a_pos = P_pos @ r.T + t
        a_rot = np.einsum("ij,kjl->kil", r, est.rot[ks])
        res.segments.append(a_pos)
        st = est.t[ks]
        for i in range(len(ks)):
            target = st[i] + delta_s
            j = int(np.searchsorted(st, target))
            if j == len(st) or (j > 0 and target - st[j - 1] < st[j] - target):
                j -= 1
            if j <= i or abs(st[j] - target) > tol:
                continue
            # E = (Q_i⁻¹ Q_j)⁻¹ (P_i⁻¹ P_j); only its translation is needed.
            gr_i, gr_j = gt.rot[g[i]], gt.rot[g[j]]
            q_rel_r = gr_i.T @ gr_j
            q_rel_t = gr_i.T @ (Q_pos[j] - Q_pos[i])
            p_rel_r = a_rot[i].T @ a_rot[j]
            p_rel_t = a_rot[i].T @ (a_pos[j] - a_pos[i])
            errors.append(np.linalg.norm(q_rel_r.T @ (p_rel_t - q_rel_t)))
    res.rpe = np.array(errors)
    return res


def ground_plane_axes(gt):
    """The two world axes to plot and whether they are the ground plane. 'Up' is taken as minus the
    mean camera y axis (OpenCV cameras point y down when held or mounted upright); when one world
    axis is clearly that (|cos| > 0.9) it is dropped: a top view. A camera pitched towards a desk
    leaves this ambiguous; then the axis along which the ground truth moves least is dropped."""
    up = -gt.rot[:, :, 1].mean(0)
    up /= max(np.linalg.norm(up), 1e-12)
    if np.abs(up).max() > 0.9:
        drop, top = int(np.argmax(np.abs(up))), True
    else:
        drop, top = int(np.argmin(gt.pos.std(0))), False
    a, b = [i for i in range(3) if i != drop]
    return a, b, top


def limits(xy):
    """Plot limits around the ground truth with room for estimates that drift, not for runaways."""
    lo, hi = xy.min(0), xy.max(0)
    pad = np.maximum(0.5 * (hi - lo).max(), 0.15)
    return [(lo[0] - pad, hi[0] + pad), (lo[1] - pad, hi[1] + pad)]


def csv_column(path, col):
    try:
        with open(path) as f:
            return [float(r[col]) for r in csv.DictReader(f) if r.get(col) not in (None, "")]
    except (OSError, KeyError, ValueError):
        return []


def label(cfg):
    return PEER_LABELS.get(cfg, cfg)


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def fmt(x, digits=4):
    return "—" if x is None else f"{x:.{digits}f}"


def spread(values, digits=1):
    """'mean [min–max]' of per-run values (the mean alone for one run)."""
    if not values:
        return "—"
    m = statistics.mean(values)
    if len(values) == 1:
        return f"{m:.{digits}f}"
    return f"{m:.{digits}f} [{min(values):.{digits}f}–{max(values):.{digits}f}]"


def read_meta(path):
    meta, seq_info = {"experiments": []}, {}
    with open(path) as f:
        for line in f:
            parts = line.rstrip("\n").split("\t")
            if parts[0] == "sequence_info":
                seq_info[parts[1]] = (parts[2], parts[3] if len(parts) > 3 else "")
            elif parts[0] == "experiment" and len(parts) >= 5:
                meta["experiments"].append({"label": parts[1], "base": parts[2], "what": parts[3],
                                            "set": parts[4]})
            elif len(parts) >= 2:
                meta[parts[0]] = parts[1]
    return meta, seq_info


class Entry:
    """All runs of one configuration (or peer method) on one sequence."""

    def __init__(self, seq, cfg, kind):
        self.seq, self.cfg, self.kind, self.runs = seq, cfg, kind, []

    def first(self):
        return self.runs[0]

    def totals(self, key="mean_ms"):
        vals = []
        for r in self.runs:
            t = (r["stats"] or {}).get("stages", {}).get("total")
            if t and key in t:
                vals.append(t[key])
        return vals

    def identical(self):
        """None if all runs' trajectories are byte-identical, else a description of the spread."""
        texts = []
        for r in self.runs:
            try:
                with open(r["trajectory"]) as f:
                    texts.append(f.read())
            except OSError:
                texts.append(None)
        if len(set(texts)) <= 1:
            return None
        rmse = [r["eval"]["rpe_trans_rmse_m"] for r in self.runs if r["eval"]]
        ate = [r["eval"]["ate_rmse_m"] for r in self.runs if r["eval"]]
        return (f"{self.seq} / {label(self.cfg)}: the {len(self.runs)} runs' trajectories differ "
                f"(RPE RMSE {min(rmse):.4f}–{max(rmse):.4f}, ATE {min(ate):.4f}–{max(ate):.4f} m)"
                if rmse and ate else f"{self.seq} / {label(self.cfg)}: the runs' trajectories differ")


def read_manifest(path):
    entries, order, special = {}, [], []
    with open(path) as f:
        for row in csv.DictReader(f, delimiter="\t"):
            row["stats"] = load_json(row["stats"]) if row["status"] != "failed" else None
            row["eval"] = load_json(row["eval"]) if row["status"] == "ok" else None
            if row["kind"] in ("replay", "peer"):
                key = (row["sequence"], row["config"])
                if key not in entries:
                    entries[key] = Entry(row["sequence"], row["config"], row["kind"])
                    order.append(key)
                entries[key].runs.append(row)
            else:
                special.append(row)
    return entries, order, special


def machine_section(meta, manifest_rows):
    loads = [float(r["load1"]) for r in manifest_rows if r.get("load1")]
    dirty = int(meta.get("dirty", "0") or 0)
    commit = meta.get("commit", "?") + (f" plus {dirty} uncommitted changed files" if dirty else "")
    lines = [
        f"- command: `{meta.get('command')}`",
        f"- date: {meta.get('date')}; commit {commit}",
        f"- machine: {meta.get('cpu')}, {meta.get('cores')} cores, {meta.get('memory')} RAM, "
        f"{meta.get('os')}, OpenCV {meta.get('opencv')}, Release build",
        f"- load average (1/5/15 min) before: {meta.get('load_before')}, after: {meta.get('load_after')}"
        + (f"; 1-min load after each run: {min(loads):.2f}–{max(loads):.2f}" if loads else ""),
        f"- runs per configuration and sequence: {meta.get('runs')}; configurations: `{meta.get('configs')}`",
    ]
    return lines


def accuracy_tables(entries, order, seq_info, plots_rel):
    out, notes = [], []
    seqs = list(dict.fromkeys(s for s, _ in order))
    for seq in seqs:
        keys = [k for k in order if k[0] == seq]
        kind, how = seq_info.get(seq, ("recorded", ""))
        out.append(f"### {seq}\n")
        if how:
            out.append(f"Source: rendered with `mmvo_synth {how.split(', with ')[0]}`"
                       + (f" and the settings `{how.split(', with ', 1)[1]}`" if ", with " in how else "") + ".\n")
        else:
            out.append(f"Source: {kind} sequence `{seq}`.\n")
        out.append("| configuration | frames | tracked | lost events | RPE RMSE [m/s] | RPE mean | RPE max | "
                   "rot. RPE RMSE [°/s] | ATE RMSE [m] | completeness | ms/frame mean [min–max] | p95 | ×RgbdOdometry |")
        out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        peer_means = entries[(seq, "peer_rgbd")].totals() if (seq, "peer_rgbd") in entries else []
        for key in keys:
            e = entries[key]
            r = e.first()
            s, ev = r["stats"] or {}, r["eval"]
            if r["status"] == "failed":
                out.append(f"| {label(e.cfg)} | failed: see `{os.path.relpath(r['log'])}` |" + " |" * 11)
                continue
            ratio = "—"
            means = e.totals()
            if peer_means and len(peer_means) == len(means) and e.cfg != "peer_rgbd":
                ratio = spread([a / b for a, b in zip(means, peer_means)], 2)
            acc = ([fmt(ev.get("rpe_trans_rmse_m")), fmt(ev.get("rpe_trans_mean_m")), fmt(ev.get("rpe_trans_max_m")),
                    fmt(ev.get("rpe_rot_rmse_deg"), 3), fmt(ev.get("ate_rmse_m")), fmt(ev.get("completeness"), 3)]
                   if ev else [f"{r['status']}: see `{os.path.relpath(r['trajectory'][:-4] + '.eval.log')}`"]
                   + ["—"] * 5)
            p95 = e.totals("p95_ms")
            out.append(f"| {label(e.cfg)} | {s.get('frames', '—')} | {s.get('tracked_frames', '—')} | "
                       f"{s.get('lost_events', '—')} | " + " | ".join(acc) +
                       f" | {spread(means)} | {spread(p95)} | {ratio} |")
            diff = e.identical()
            if diff:
                notes.append(diff)
            if ev and r.get("python_rmse") is not None and abs(r["python_rmse"] - ev["rpe_trans_rmse_m"]) > 1e-4:
                notes.append(f"{seq} / {label(e.cfg)}: the plotted RPE pairs give RMSE {r['python_rmse']:.4f}, "
                             f"mmvo_eval {ev['rpe_trans_rmse_m']:.4f}")
        out.append("")
        out.append(f"![{seq}: aligned trajectories]({plots_rel}/{seq}_trajectories.png) "
                   f"![{seq}: RPE distribution]({plots_rel}/{seq}_rpe.png)\n")
    return out, notes


def short_name(seq):
    return seq.replace("tum_", "").replace("_head", "").replace("synthetic_", "syn. ")


def ablation_tables(entries, order, configs):
    """RPE and ATE per sequence (rows) and configuration (columns), from the tables above."""
    seqs = list(dict.fromkeys(s for s, _ in order))
    cfgs = [c for c in configs if any((s, c) in entries for s in seqs)]
    out = []
    for title, key, digits in (("RPE RMSE [m/s]", "rpe_trans_rmse_m", 4), ("ATE RMSE [m]", "ate_rmse_m", 4)):
        out += [f"{title}, first run of each configuration (the same cells as the per-sequence tables above); "
                "the best MMVO configuration of each row in bold:", "",
                "| sequence | " + " | ".join(cfgs) + " |", "|---|" + "---|" * len(cfgs)]
        for seq in seqs:
            vals = []
            for c in cfgs:
                e = entries.get((seq, c))
                ev = e.first()["eval"] if e else None
                vals.append(ev.get(key) if ev else None)
            known = [v for v in vals if v is not None]
            best = min(known) if known else None
            cells = [("**" + fmt(v, digits) + "**") if v is not None and v == best else fmt(v, digits) for v in vals]
            out.append(f"| {seq} | " + " | ".join(cells) + " |")
        out.append("")
        if len(cfgs) > 1 and "orb" in cfgs:
            out.append(f"Change of {title.split()[0]} against `orb` [%]:")
            out += ["", "| sequence | " + " | ".join(c for c in cfgs if c != "orb") + " |",
                    "|---|" + "---|" * (len(cfgs) - 1)]
            for seq in seqs:
                e0 = entries.get((seq, "orb"))
                base = (e0.first()["eval"] or {}).get(key) if e0 else None
                cells = []
                for c in cfgs:
                    if c == "orb":
                        continue
                    e = entries.get((seq, c))
                    v = (e.first()["eval"] or {}).get(key) if e else None
                    cells.append("—" if v is None or not base else f"{100.0 * (v - base) / base:+.0f}")
                out.append(f"| {seq} | " + " | ".join(cells) + " |")
            out.append("")
    return out


def experiments_section(meta, special, entries, order):
    """One row per variant of scripts/experiments.tsv: RPE and ATE per sequence and the change
    against the variant's base configuration in the same benchmark run."""
    exps = meta.get("experiments", [])
    if not exps:
        return ["No experiments in this run (`--experiments none`)."]
    seqs = list(dict.fromkeys(s for s, _ in order))
    runs = {(r["sequence"], r["config"]): r for r in special if r["kind"] == "experiment"}
    out = [f"Variants from `{meta.get('experiments_file', 'scripts/experiments.tsv')}`, each run once per sequence "
           "with `mmvo_replay --config BASE --set ...` (the tracker is deterministic); each cell is "
           "RPE RMSE [m/s] / ATE RMSE [m], and in brackets the change of RPE against the base "
           "configuration's first run in the same benchmark.", "",
           "| variant | what it changes | " + " | ".join(short_name(q) for q in seqs) + " |",
           "|---|---|" + "---|" * len(seqs)]
    for x in exps:
        cells = []
        for seq in seqs:
            r = runs.get((seq, x["label"]))
            base = entries.get((seq, x["base"]))
            bev = base.first()["eval"] if base else None
            if not r:
                cells.append("—")
                continue
            if r["status"] != "ok" or not r["eval"]:
                cells.append(f"{r['status']}")
                continue
            ev = r["eval"]
            cell = f"{fmt(ev.get('rpe_trans_rmse_m'))} / {fmt(ev.get('ate_rmse_m'))}"
            if bev and bev.get("rpe_trans_rmse_m"):
                d = 100.0 * (ev["rpe_trans_rmse_m"] - bev["rpe_trans_rmse_m"]) / bev["rpe_trans_rmse_m"]
                cell += f" ({d:+.1f} %)"
            if (r.get("stats") or {}).get("lost_events"):
                cell += f", {r['stats']['lost_events']} lost"
            cells.append(cell)
        out.append(f"| `{x['label']}` | {x['what']} (`{x['set']}` on `{x['base']}`) | " + " | ".join(cells) + " |")
    out.append("")
    ref = [f"| `{b}` (reference) | the base configuration itself | " + " | ".join(
        (f"{fmt(e.first()['eval'].get('rpe_trans_rmse_m'))} / {fmt(e.first()['eval'].get('ate_rmse_m'))}"
         if (e := entries.get((q, b))) and e.first()["eval"] else "—") for q in seqs) + " |"
        for b in dict.fromkeys(x["base"] for x in exps)]
    out[4:4] = ref
    return out


def stage_table(entries, order, special, stage_seq):
    keys = [k for k in order if k[0] == stage_seq and any(r["stats"] for r in entries[k].runs)]
    if not keys:
        return [f"No runs on {stage_seq}."]
    stages_seen = set()
    for k in keys:
        for r in entries[k].runs:
            stages_seen.update(((r["stats"] or {}).get("stages") or {}).keys())
    stages = [s for s in STAGE_ORDER if s in stages_seen] + sorted(stages_seen - set(STAGE_ORDER))
    head = "| stage [ms] | " + " | ".join(label(entries[k].cfg) for k in keys) + " |"
    out = [head, "|---|" + "---|" * len(keys)]
    for st in stages:
        cells = []
        for k in keys:
            vals = [((r["stats"] or {}).get("stages") or {}).get(st) for r in entries[k].runs]
            vals = [v for v in vals if v]
            if not vals:
                cells.append("—")
                continue
            mean = statistics.mean(v["mean_ms"] for v in vals)
            p95 = statistics.mean(v["p95_ms"] for v in vals)
            mx = max(v["max_ms"] for v in vals)
            cells.append(f"{mean:.2f} / {p95:.2f} / {mx:.2f}")
        name = f"**{st}**" if st in ("extraction", "matching", "motion", "total") else st
        out.append(f"| {name} | " + " | ".join(cells) + " |")
    # Feature counts: points and lines from the replay CSV, per detector from mmvo_bench.
    feats = {r["config"]: load_json(r["trajectory"][:-4] + ".json") for r in special
             if r["kind"] == "features" and r["sequence"] == stage_seq}
    detectors = sorted({d for f in feats.values() if f for d in f.get("features", {})})
    for d in detectors:
        cells = []
        for k in keys:
            f = (feats.get(entries[k].cfg) or {}).get("features", {}).get(d)
            cells.append(f"{f['mean']:.0f} (max {f['max']:.0f})" if f else "—")
        out.append(f"| features/frame: {d} | " + " | ".join(cells) + " |")
    for col, what in (("features", "points (all detectors)"), ("lines", "line segments")):
        cells = []
        for k in keys:
            vals = csv_column(entries[k].first()["frames_csv"], col) if entries[k].kind == "replay" else []
            cells.append(f"{np.mean(vals):.0f}" if vals else "—")
        out.append(f"| {what}/frame (replay CSV) | " + " | ".join(cells) + " |")
    return out


def realtime_section(special):
    rows = [r for r in special if r["kind"] == "realtime"]
    if not rows:
        return ["No recorded sequence in this run, so no real-time replay."]
    if all(r["status"] == "unavailable" for r in rows):
        return ["**real-time replay not available in this build** (`mmvo_replay --realtime` was rejected; "
                f"see `{os.path.relpath(rows[0]['log'])}`)."]
    out = ["| sequence | configuration | frames tracked | dropped frames | latency mean [ms] | p95 | max | "
           "ms/frame mean | RPE RMSE [m/s] | ATE RMSE [m] | completeness |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["status"] in ("failed", "unavailable"):
            out.append(f"| {r['sequence']} | {label(r['config'])} | {r['status']}: see `{os.path.relpath(r['log'])}` |"
                       + " |" * 8)
            continue
        s, ev = r["stats"] or {}, r["eval"] or {}
        lat = s.get("latency") or {}
        out.append(f"| {r['sequence']} | {label(r['config'])} | {s.get('frames', '—')} | {s.get('dropped_frames', '—')} | "
                   f"{fmt(lat.get('mean_ms'), 1)} | {fmt(lat.get('p95_ms'), 1)} | {fmt(lat.get('max_ms'), 1)} | "
                   f"{fmt(s.get('stages', {}).get('total', {}).get('mean_ms'), 1)} | "
                   f"{fmt(ev.get('rpe_trans_rmse_m'))} | {fmt(ev.get('ate_rmse_m'))} | {fmt(ev.get('completeness'), 3)} |")
    return out


def peer_rgbd_ms(entries, seq):
    """Mean time per frame of the OpenCV RgbdOdometry peer on `seq` in this run (mean over runs), or None."""
    e = entries.get((seq, "peer_rgbd"))
    vals = e.totals() if e else []
    return sum(vals) / len(vals) if vals else None


def longrun_section(entries, special):
    rows = [r for r in special if r["kind"] == "longrun"]
    rt = [r for r in special if r["kind"] == "longrun_realtime"]
    if not rows and not rt:
        return ["No long runs in this run (`--quick`, or no recorded sequence)."]
    out = []
    if rows:
        seq = rows[0]["sequence"]
        peer = peer_rgbd_ms(entries, seq)
        out += [f"`mmvo_bench {seq} --loops 8 --bounce --config CFG` (sequential, BA inline): the clip forward, "
                "backward, forward, ... as one continuous path over the same ground, so that the map grows as on "
                "a long sequence. The tracker's time per frame without BA, over the whole run and its first and "
                "last 1,000 frames (mean / p95 ms); BA per keyframe (mean / p95 ms); ×RgbdOdometry is the whole "
                "run's mean over the OpenCV peer's mean time per frame on the same clip in this run"
                + (f" ({peer:.1f} ms)." if peer else " (peer missing)."), "",
                "| configuration | frames | tracker w/o BA | first 1,000 | last 1,000 | BA per keyframe | ×RgbdOdometry |",
                "|---|---|---|---|---|---|---|"]
        for r in rows:
            s = r["stats"] or {}
            g = s.get("tracker_without_ba") or {}
            ba = s.get("stages", {}).get("ba") or {}

            def pair(x):
                return f"{fmt((x or {}).get('mean_ms'), 1)} / {fmt((x or {}).get('p95_ms'), 1)}"
            mean = (g.get("all") or {}).get("mean_ms")
            ratio = f"{mean / peer:.2f}" if mean and peer else "—"
            ba_cell = f"{fmt(ba.get('mean_ms'), 1)} / {fmt(ba.get('p95_ms'), 1)}" if ba else "—"
            out.append(f"| {label(r['config'])} | {s.get('frames', '—')} | {pair(g.get('all'))} | {pair(g.get('first'))} | "
                       f"{pair(g.get('last'))} | {ba_cell} | {ratio} |")
        out.append("")
    if rt:
        out += ["`mmvo_replay synthetic_handheld_long --config CFG --realtime --read-ahead 1500` (rendered hand-held "
                "sequence, decoded ahead whole as a live camera delivers frames; BA on its own thread): tracker time "
                "per frame, its growth (first and last 500 frames), dropped frames, BA per keyframe on its thread.", "",
                "| configuration | frames | ms/frame mean | p95 | first 500 | last 500 | dropped | BA mean / p95 | "
                "RPE RMSE [m/s] | ATE RMSE [m] |", "|---|---|---|---|---|---|---|---|---|---|"]
        for r in rt:
            if r["status"] == "failed":
                out.append(f"| {label(r['config'])} | failed: see `{os.path.relpath(r['log'])}` |" + " |" * 8)
                continue
            s, ev = r["stats"] or {}, r["eval"] or {}
            tot = s.get("stages", {}).get("total") or {}
            vals = csv_column(r["frames_csv"], "total_ms")
            first = sum(vals[:500]) / len(vals[:500]) if vals else None
            last = sum(vals[-500:]) / len(vals[-500:]) if vals else None
            m = s.get("map") or {}
            out.append(f"| {label(r['config'])} | {s.get('frames', '—')} | {fmt(tot.get('mean_ms'), 1)} | "
                       f"{fmt(tot.get('p95_ms'), 1)} | {fmt(first, 1)} | {fmt(last, 1)} | {s.get('dropped_frames', '—')} | "
                       f"{fmt(m.get('ba_mean_ms'), 1)} / {fmt(m.get('ba_p95_ms'), 1)} | "
                       f"{fmt(ev.get('rpe_trans_rmse_m'))} | {fmt(ev.get('ate_rmse_m'))} |")
    return out


def memory_section(special, plots_dir, plots_rel, meta):
    rows = [r for r in special if r["kind"] == "memory"]
    if not rows:
        return ["Not measured in this run (`--quick` or `--memory-frames 0`)."], None
    m = load_json(rows[0]["trajectory"][:-4] + ".json")
    if not m or "memory" not in m:
        return [f"The memory run wrote no samples: see `{os.path.relpath(rows[0]['log'])}`."], None
    samples = m["memory"]["samples"]
    frames = np.array([s["frame"] for s in samples])
    rss = np.array([s["rss_mb"] for s in samples])
    after = rss[frames >= 1000]
    fig, ax = plt.subplots(figsize=(7, 3.2))
    ax.plot(frames, rss, "o-", ms=3, label="VmRSS")
    ax.plot(frames, [s["hwm_mb"] for s in samples], "--", label="VmHWM (peak so far)")
    ax.axvline(1000, color="grey", lw=0.8)
    ax.set_xlabel("frames tracked")
    ax.set_ylabel("MiB")
    ax.set_ylim(0, max(rss.max() * 1.15, 10))
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(plots_dir, "memory_rss.png"), dpi=110)
    plt.close(fig)
    total = m["stages"]["total"]
    m["record_config"] = rows[0]["config"]  # the configuration the run used, for the targets table
    out = [f"`mmvo_bench --synthetic {meta.get('memory_frames')} --trajectory handheld --config {rows[0]['config']} --rss-every "
           f"{meta.get('rss_every')}` rendered (640×480, sensor noise) and tracked "
           f"{samples[-1]['frame']} frames in memory in {m['wall_s']:.0f} s wall ({m['wall_s'] / samples[-1]['frame'] * 1000:.0f} "
           f"ms/frame including rendering; tracking alone {total['mean_ms']:.1f} ms mean, p95 {total['p95_ms']:.1f}).", "",
           f"- peak resident set (VmHWM): **{m['memory']['peak_rss_mb']:.1f} MiB**",
           f"- VmRSS after frame 1,000 ranged {after.min():.1f}–{after.max():.1f} MiB "
           f"(change from the first to the last sample at or after frame 1,000: {after[-1] - after[0]:+.1f} MiB)"
           if after.size else "- fewer than 1,000 frames: no samples after frame 1,000", "",
           f"![resident memory over the run]({plots_rel}/memory_rss.png)", "",
           "| frames | " + " | ".join(str(f) for f in frames[:: max(1, len(frames) // 10)]) + " |",
           "|---|" + "---|" * len(frames[:: max(1, len(frames) // 10)]),
           "| VmRSS [MiB] | " + " | ".join(f"{v:.1f}" for v in rss[:: max(1, len(frames) // 10)]) + " |"]
    return out, m


def realtime_configs(special):
    """The configurations that ran with --realtime, in the order they ran."""
    return list(dict.fromkeys(r["config"] for r in special if r["kind"] == "realtime"))


def targets_section(entries, special, real_seqs, mem):
    """Issue 5's targets for `full` (the thesis system), the local map's for `full_map` and the speed
    targets, all from the measured data; a row is left out when its measurement is missing from this run."""
    out = ["| target | measured here | met |", "|---|---|---|"]
    budget_mean, budget_p95 = FRAME_BUDGET_MS

    def row(text, value, ok):
        out.append(f"| {text} | {value} | {'yes' if ok else '**no**'} |" if ok is not None else f"| {text} | {value} | — |")

    def first_eval(e):
        return e.first()["eval"] if e and e.runs and e.first()["eval"] else None

    def dropped_rows(cfgs, tag):
        for r in special:
            if r["kind"] == "realtime" and r["config"] in cfgs and r["stats"] and "dropped_frames" in r["stats"]:
                row(f"{tag} zero dropped frames, `{r['config']}` `--realtime` ({r['sequence']})",
                    str(r["stats"]["dropped_frames"]), r["stats"]["dropped_frames"] == 0)

    # Issue 5: `full`.
    tag = "(issue 5)"
    for seq in real_seqs:
        full = entries.get((seq, "full"))
        if full and full.totals():
            row(f"{tag} `full` mean ≤ {budget_mean:.0f} ms, p95 ≤ {budget_p95:.0f} ms ({seq})",
                f"{spread(full.totals())} / {spread(full.totals('p95_ms'))} ms",
                statistics.mean(full.totals()) <= budget_mean and statistics.mean(full.totals("p95_ms")) <= budget_p95)
        orb = entries.get((seq, "orb"))
        if orb and orb.totals():
            row(f"{tag} `orb` mean ≤ 10 ms ({seq})", f"{spread(orb.totals())} ms", statistics.mean(orb.totals()) <= 10)
        peer = entries.get((seq, "peer_rgbd"))
        if full and full.totals() and peer and peer.totals():
            row(f"{tag} `full` time ≤ RgbdOdometry ({seq})", f"{spread(full.totals())} vs {spread(peer.totals())} ms",
                statistics.mean(full.totals()) <= statistics.mean(peer.totals()))
        for p in ("peer_rgbd", "peer_icp"):
            a, b = first_eval(full), first_eval(entries.get((seq, p)))
            if a and b:
                a, b = a["rpe_trans_rmse_m"], b["rpe_trans_rmse_m"]
                row(f"{tag} `full` RPE < {label(p)} ({seq})", f"{a:.4f} vs {b:.4f} m/s", a < b)
    dropped_rows(("full",), tag)
    if mem:
        cfg = mem["record_config"]
        row(f"{tag} peak RSS ≤ 300 MB over ≥ 5,000 frames (`{cfg}`)",
            f"{mem['memory']['peak_rss_mb']:.1f} MiB over {mem['memory']['samples'][-1]['frame']} frames",
            mem["memory"]["peak_rss_mb"] * 1.048576 <= 300 and mem["memory"]["samples"][-1]["frame"] >= 5000)

    # The local map: `full_map` against `full` and the recorded ORB-SLAM2 trajectory, its time per
    # frame, its bundle adjustment per keyframe and its real-time replay.
    tag = "(local map)"
    for seq in real_seqs:
        fm = entries.get((seq, "full_map"))
        if not fm:
            continue
        fm_ev = first_eval(fm)
        for ref, ref_label in (("full", "`full`"), ("peer_orbslam2", "ORB-SLAM2")):
            ref_ev = first_eval(entries.get((seq, ref)))
            for key, what, unit in (("ate_rmse_m", "ATE RMSE", "m"), ("rpe_trans_rmse_m", "RPE RMSE", "m/s")):
                if not fm_ev or fm_ev.get(key) is None:
                    continue
                if ref_ev and ref_ev.get(key) is not None:
                    row(f"{tag} `full_map` {what} ≤ {ref_label} ({seq})",
                        f"{fm_ev[key]:.4f} vs {ref_ev[key]:.4f} {unit}", fm_ev[key] <= ref_ev[key])
                elif ref == "full":
                    row(f"{tag} `full_map` {what} ({seq})", f"{fm_ev[key]:.4f} {unit}", None)
        # Tracking-thread time: what the tracking thread does per frame in the pipelined and real-time
        # arrangements (extraction runs on the other thread, bundle adjustment on its own), from the
        # per-frame CSV of the sequential runs: total - extraction - inline BA. Beside it the whole
        # frame without BA (one thread doing both halves).
        track, whole = [], []
        for r in fm.runs:
            tot, ext, ba = (csv_column(r["frames_csv"], c) for c in ("total_ms", "extraction_ms", "ba_ms"))
            if tot and len(tot) == len(ext) == len(ba):
                track.append(np.array(tot) - np.array(ext) - np.array(ba))
                whole.append(np.array(tot) - np.array(ba))
        if track:
            t_mean, t_p95 = [float(np.mean(t)) for t in track], [float(np.percentile(t, 95)) for t in track]
            w_mean, w_p95 = [float(np.mean(t)) for t in whole], [float(np.percentile(t, 95)) for t in whole]
            row(f"{tag} `full_map` tracking-thread time per frame mean ≤ 30 ms, p95 ≤ 40 ms ({seq})",
                f"{spread(t_mean)} / {spread(t_p95)} ms (whole frame without BA: {spread(w_mean)} / {spread(w_p95)} ms)",
                statistics.mean(t_mean) <= 30 and statistics.mean(t_p95) <= 40)
        # Bundle adjustment per keyframe: the replay's `map` summary (every BA taken into the map).
        maps = [(r["stats"] or {}).get("map") or {} for r in fm.runs]
        maps = [m for m in maps if m.get("ba_runs")]
        if maps:
            inline = all("ba" in ((r["stats"] or {}).get("stages") or {}) for r in fm.runs if r["stats"])
            row(f"{tag} `full_map` bundle adjustment per keyframe, mean / p95 ({seq})",
                f"{spread([m['ba_mean_ms'] for m in maps])} / {spread([m['ba_p95_ms'] for m in maps])} ms "
                f"({spread([m['ba_runs'] for m in maps], 0)} BAs per run{', inline' if inline else ''})", None)
    dropped_rows([c for c in realtime_configs(special) if c != "full"], tag)

    # Speed (60 Hz on two cores): the default configuration's frame without its bundle adjustment
    # (sequential replay: extraction and tracking one after the other; BA inline is taken out, as it
    # runs on its own thread live), the same in the real-time replay (BA on its own thread beside
    # the tracker, competing for the two cores), and `orb`.
    tag = "(speed)"
    for seq in real_seqs:
        fm = entries.get((seq, "full_map"))
        whole = []
        for r in (fm.runs if fm else []):
            tot, ba = (csv_column(r["frames_csv"], c) for c in ("total_ms", "ba_ms"))
            if tot and len(tot) == len(ba):
                whole.append(np.array(tot) - np.array(ba))
        if whole:
            w_mean, w_p95 = [float(np.mean(t)) for t in whole], [float(np.percentile(t, 95)) for t in whole]
            row(f"{tag} `full_map` frame without BA mean ≤ 16 ms, p95 ≤ 25 ms, sequential ({seq})",
                f"{spread(w_mean)} / {spread(w_p95)} ms", statistics.mean(w_mean) <= 16 and statistics.mean(w_p95) <= 25)
        for r in special:
            if r["kind"] == "realtime" and r["config"] == "full_map" and r["sequence"] == seq and r["stats"]:
                t = (r["stats"].get("stages") or {}).get("total") or {}
                if "mean_ms" in t:
                    row(f"{tag} `full_map` `--realtime` tracker time per frame (BA on its own thread) mean ≤ 16 ms, "
                        f"p95 ≤ 25 ms ({seq})", f"{t['mean_ms']:.1f} / {t['p95_ms']:.1f} ms",
                        t["mean_ms"] <= 16 and t["p95_ms"] <= 25)
        orb = entries.get((seq, "orb"))
        if orb and orb.totals():
            row(f"{tag} `orb` mean ≤ 4 ms ({seq})", f"{spread(orb.totals())} ms", statistics.mean(orb.totals()) <= 4)
    return out


def plots(entries, order, plots_dir):
    for seq in dict.fromkeys(s for s, _ in order):
        keys = [k for k in order if k[0] == seq]
        first = entries[keys[0]].first()
        gt = ground_truth_of(first["sequence_dir"])
        if gt is None:
            continue
        # Ground truth over the replayed span only (quick runs replay a prefix).
        spans = [read_tum(entries[k].first()["trajectory"]).t for k in keys if entries[k].first()["status"] == "ok"]
        spans = [t for t in spans if len(t)]
        if spans:
            inside = (gt.t >= min(t[0] for t in spans) - 0.05) & (gt.t <= max(t[-1] for t in spans) + 0.05)
            gt = Poses(gt.t[inside], gt.pos[inside], gt.rot[inside], gt.origin[inside])
        if len(gt.t) < 2:
            continue
        a, b, top = ground_plane_axes(gt)
        fig, ax = plt.subplots(figsize=(6.5, 5.5))
        ax.plot(gt.pos[:, a], gt.pos[:, b], color="black", lw=2.2, label="ground truth")
        box = limits(gt.pos[:, [a, b]])
        errors, names = [], []
        for k in keys:
            r = entries[k].first()
            if r["status"] != "ok":
                continue
            res = align_and_rpe(gt, r["trajectory"])
            r["python_rmse"] = float(np.sqrt(np.mean(np.square(res.rpe)))) if len(res.rpe) else None
            style = ":" if k[1].startswith("peer_") else "-"
            for i, seg in enumerate(res.segments):
                ax.plot(seg[:, a], seg[:, b], style, lw=1.1, color=f"C{keys.index(k)}",
                        label=label(k[1]) if i == 0 else None)
            errors.append(res.rpe)
            names.append(label(k[1]).replace("OpenCV ", "OpenCV\n"))
        ax.set_xlim(*box[0])
        ax.set_ylim(*box[1])
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel(f"{'xyz'[a]} [m]")
        ax.set_ylabel(f"{'xyz'[b]} [m]")
        view = "top view" if top else f"{'xyz'[a]}–{'xyz'[b]} plane (most motion; up is ambiguous)"
        ax.set_title(f"{seq}: {view}, SE(3)-aligned per origin", fontsize=10)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(plots_dir, f"{seq}_trajectories.png"), dpi=100)
        plt.close(fig)
        fig, ax = plt.subplots(figsize=(1.2 * max(len(names), 4) + 1, 4))
        if errors:
            ax.boxplot(errors, labels=names, showfliers=True, flierprops={"markersize": 2})
        ax.set_ylabel("translational RPE over Δ = 1 s [m]")
        ax.set_title(f"{seq}: RPE distribution (first run)")
        ax.grid(alpha=0.3, axis="y")
        plt.setp(ax.get_xticklabels(), fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(plots_dir, f"{seq}_rpe.png"), dpi=100)
        plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--manifest", required=True)
    p.add_argument("--meta", required=True)
    p.add_argument("--notes", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--plots", required=True)
    p.add_argument("--imu", default="", help="Markdown of scripts/imu_stress.sh (section IMU); absent: none")
    p.add_argument("--load", default="", help="Markdown of scripts/load_benchmark.sh (real time under load); absent: none")
    args = p.parse_args()
    meta, seq_info = read_meta(args.meta)
    entries, order, special = read_manifest(args.manifest)
    with open(args.manifest) as f:
        all_rows = list(csv.DictReader(f, delimiter="\t"))
    os.makedirs(args.plots, exist_ok=True)
    for old in glob.glob(os.path.join(args.plots, "*.png")):
        os.remove(old)
    plots_rel = os.path.relpath(args.plots, os.path.dirname(os.path.abspath(args.out)))
    plots(entries, order, args.plots)  # before the tables: fills in the python RPE check

    real_seqs = [s for s in dict.fromkeys(s for s, _ in order) if seq_info.get(s, ("recorded",))[0] == "recorded"]
    stage_seq = meta.get("stage_sequence", "")
    quick = meta.get("quick") == "1"
    md = ["# MMVO benchmarks", "",
          "Generated by `scripts/benchmark.sh` (do not edit by hand: the hand-written notes are "
          "`docs/benchmark_notes.md`, appended at the end).", ""]
    if quick:
        md += [f"> **QUICK RUN** (`--quick`): {meta.get('runs')} run(s), the first {meta.get('max_frames')} frames of each sequence, "
               "no memory run. These numbers are for testing the script, not for comparison.", ""]
    if meta.get("peer_note"):
        md += [f"> **WARNING — OpenCV peer: {meta['peer_note']}.** "
               + ("The peer rows, speed ratios and peer comparisons are missing from this report."
                  if meta.get("peer_status") != "ok" else ""), ""]
    md += ["## Run", ""] + machine_section(meta, all_rows)
    md += [f"- wall time of the whole benchmark (build check to report): "
           f"{(float(meta.get('runs_end_epoch', time.time())) - float(meta['start_epoch'])) / 60:.1f} min", ""]
    md += ["Accuracy: RPE is the translational relative pose error over Δ = 1 s (evo convention, "
           "`mmvo_eval --delta 1s`), in m per second of motion; rotational RPE in ° per 1 s; ATE after "
           "Umeyama SE(3) alignment per coordinate origin; completeness = estimated poses / frames with "
           "ground truth (associated within 0.02 s). Accuracy is from the first run; time per frame "
           "(`total` stage, extraction to pose) is the mean of the per-run means with the range over "
           "runs; ×RgbdOdometry is the per-run ratio of mean time per frame to the OpenCV RgbdOdometry "
           "peer on the same sequence in the same run.", ""]
    md += ["## Targets", ""] + targets_section(entries, special, real_seqs, None) + [""]
    acc, notes = accuracy_tables(entries, order, seq_info, plots_rel)
    md += ["## Accuracy and time per frame (Tables 5.4/5.5 in form)", ""] + acc
    n_runs = int(meta.get("runs", "1"))
    if n_runs > 1:
        md += (["Repeatability: " + ("every configuration gave byte-identical trajectories in all "
                                     f"{n_runs} runs." if not [n for n in notes if "differ" in n] else "")] +
               [f"- {n}" for n in notes] + [""])
    elif notes:
        md += [f"- {n}" for n in notes] + [""]
    md += ["## Ablation: what each collaboration method buys", ""]
    md += ablation_tables(entries, order, meta.get("configs", "").split())
    md += ["## Experiments: the comparisons quoted in the docs and configuration comments", ""]
    md += experiments_section(meta, special, entries, order) + [""]
    md += [f"## Per-stage time on {stage_seq} (Table 5.6 in form)", "",
           "Each cell: mean / p95 / max in ms per frame (mean and p95 averaged over the runs, max over all "
           "runs), from the replay JSON `stages`. Detectors run concurrently, so `detect.*` add up to more "
           "than `extraction`. Features per detector: `mmvo_bench` over the same frames (mean per frame).", ""]
    md += stage_table(entries, order, special, stage_seq) + [""]
    rt_cfgs = [f"`{c}`" for c in realtime_configs(special)]
    rt_names = ", ".join(rt_cfgs[:-1]) + " and " + rt_cfgs[-1] if len(rt_cfgs) > 1 else "".join(rt_cfgs)
    md += [f"## Real-time replay ({rt_names + ', ' if rt_names else ''}frames fed at their recorded timestamps)", "",
           f"`mmvo_replay SEQ --config CFG --realtime`{' with CFG ' + rt_names if rt_names else ''}, one row per "
           "sequence and configuration: a frame still waiting when the next one arrives is dropped; latency is "
           "arrival to pose. Accuracy and completeness are over the frames that were not dropped.", ""] \
        + realtime_section(special) + [""]
    md += ["## Long runs (growth of the map's cost)", ""] + longrun_section(entries, special) + [""]
    mem_lines, mem = memory_section(special, args.plots, plots_rel, meta)
    md += ["## Memory", ""] + mem_lines + [""]
    if mem:  # the targets table needs the memory result: rebuild it now that it is known
        i = md.index("## Targets") + 2
        j = md.index("", i)
        md[i:j] = targets_section(entries, special, real_seqs, mem)
    # The last speed change's before / after table (scripts/speed_ab.sh, kept beside the plots: it
    # needs the older build, so the benchmark does not rerun it) ...
    # ... and the relocalisation / map reuse measurements (their own commands, in the file).
    for extra in (args.imu, args.load, os.path.join(args.plots, "speed_ab.md"),
                  os.path.join(args.plots, "relocalisation.md")):
        if extra and os.path.exists(extra):
            with open(extra) as f:
                md += [f.read().rstrip(), ""]
    with open(args.notes) as f:
        md += ["## Notes (hand-written in docs/benchmark_notes.md: interpretation of the tables above)", "",
               f.read().rstrip(), ""]
    with open(args.out, "w") as f:
        f.write("\n".join(md))


if __name__ == "__main__":
    main()
