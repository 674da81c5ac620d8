"""The tables of dfki_split.sh and dfki_leave_one_out.sh from their score directories
(dfki_score.sh): held-out torque RMSE of our fit and of their four parameter files.
Usage: dfki_tables.py split OUT "FIRST RUNS" "SECOND RUNS" | dfki_tables.py loo OUT "RUNS"
       | dfki_tables.py ablation OUT ROWS "RUNS" (dfki_ablation.sh: OUT/rowK, OUT/rowK.name)
"""
import json
import sys

NAMES = [("ours", "calibrated.yaml"), ("model_1.0", None), ("model_1.1", "dfki_c1_model1_1.yaml"),
         ("model_2.0", "dfki_c1_model2.yaml"), ("model_3.0", "dfki_c1_model3.yaml")]


def rmses(score_json, scorer):
    """The held-out RMSE of each of NAMES under `scorer` (biped | dfki)."""
    models = json.load(open(score_json))["holdout"]["models"]
    out = []
    for _, key in NAMES:
        if key is None:  # model_1.0 is the prior of the scoring run
            v = [v for k, v in models.items() if k.startswith("prior")][0]
        else:
            v = [v for k, v in models.items() if k.endswith(key)][0]
        out.append(v[scorer]["rmse"])
    return out


def chosen(s):
    """identify.json's settings as a table cell: window, filter, fitted set, prior."""
    fit = s["fit"].replace("ankle.damping,ankle.coulomb,knee.damping,knee.coulomb", "friction")
    prior = f", prior {s['prior_sigma']}" if s.get("prior_sigma") else ""
    pooled = ", the joints pooled" if s.get("pooled_weights") else ""
    return f"window {s['window']:g} s, filter {s['filter']:g} s, {fit}{prior}{pooled}"


def header(extra):
    print("| " + " | ".join(extra[:-1]) + " | " + " | ".join(n for n, _ in NAMES) + " | " + extra[-1] + " |")
    print("|" + "---|" * (len(extra) + len(NAMES)))


def split(out, first, second):
    header(["fitted on", "held out", "scorer", "ours / best of theirs"])
    for side, held in (("first", second), ("second", first)):
        for sc in ("biped", "dfki"):
            sums = [0.0] * len(NAMES)
            for h in held:
                vals = rmses(f"{out}/fit_{side}/score_{h}/identify.json", sc)
                sums = [a + b for a, b in zip(sums, vals)]
                print(f"| {side} three | {h} | {sc} | " + " | ".join(f"{v:.4f}" for v in vals) +
                      f" | {vals[0] / min(vals[1:]):.3f} |")
            means = [s / len(held) for s in sums]
            print(f"| {side} three | **mean** | {sc} | " + " | ".join(f"**{v:.4f}**" for v in means) +
                  f" | **{means[0] / min(means[1:]):.3f}** |")


def loo(out, runs):
    print("| held out | scorer | " + " | ".join(n for n, _ in NAMES) + " | ours / best of theirs | settings chosen |")
    print("|---|---|" + "---|" * (len(NAMES) + 2))
    for sc in ("biped", "dfki"):
        sums, wins = [0.0] * len(NAMES), 0
        for h in runs:
            d = f"{out}/heldout_{h}"
            vals = rmses(f"{d}/score/identify.json", sc)
            s = json.load(open(f"{d}/report/identify.json")).get("settings")
            sums = [a + b for a, b in zip(sums, vals)]
            wins += vals[0] < min(vals[1:])
            print(f"| {h} | {sc} | " + " | ".join(f"{v:.4f}" for v in vals) +
                  f" | {vals[0] / min(vals[1:]):.3f} | {chosen(s) if s else 'given'} |")
        means = [x / len(runs) for x in sums]
        print(f"| **mean** | {sc} | " + " | ".join(f"**{v:.4f}**" for v in means) +
              f" | **{means[0] / min(means[1:]):.3f}** | below every file on {wins} of {len(runs)} |")


def ablation(out, rows, runs):
    print("| variant | biped: ours | dfki: ours | ours / model_1.0 (biped, dfki) | below every file | chosen (window/filter s, link prior) per fold |")
    print("|---|---|---|---|---|---|")
    for k in range(rows):
        d = f"{out}/row{k}"
        name = open(f"{d}.name").read().strip()
        mean, ref, wins, picks = {}, {}, 0, []
        for sc in ("biped", "dfki"):
            vals = [rmses(f"{d}/heldout_{h}/score/identify.json", sc) for h in runs]
            mean[sc] = sum(v[0] for v in vals) / len(runs)
            ref[sc] = min(sum(v[i] for v in vals) / len(runs) for i in range(1, len(NAMES)))
            wins += sum(v[0] < min(v[1:]) for v in vals)
        for h in runs:
            s = json.load(open(f"{d}/heldout_{h}/report/identify.json"))["settings"]
            prior = s.get("prior_sigma", "").replace("links=", "")
            picks.append(f"{s['window']:g}/{s['filter']:g}" + (f" ({prior})" if prior else ""))
        print(f"| {name} | {mean['biped']:.4f} | {mean['dfki']:.4f} | {mean['biped'] / ref['biped']:.3f}, "
              f"{mean['dfki'] / ref['dfki']:.3f} | {wins} of {2 * len(runs)} | {' '.join(picks)} |")


if __name__ == "__main__":
    if sys.argv[1] == "split":
        split(sys.argv[2], sys.argv[3].split(), sys.argv[4].split())
    elif sys.argv[1] == "ablation":
        ablation(sys.argv[2], int(sys.argv[3]), sys.argv[4].split())
    else:
        loo(sys.argv[2], sys.argv[3].split())
