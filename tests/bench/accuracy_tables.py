#!/usr/bin/python3
"""Rewrites the "## The ladders' tables" section of docs/ACCURACY.md from the ladders' CSV files
(docs/accuracy/NAME/tradeoff.csv), so the tables always show the last run of
tests/bench/tradeoff_presets.sh. Usage, from the repository root:
    /usr/bin/python3 tests/bench/accuracy_tables.py "NOTE ON THE RUN" LADDER...
"""
import csv
import sys

HEADING = "## The ladders' tables"
FIXED = ["wall_seconds", "cpu_seconds", "rays", "camera_rays", "shadow_rays", "bounce_rays",
         "relmse", "rmse", "max_abs", "pareto"]


def significant(value, digits):
    return f"{float(value):.{digits}g}"


def table(name):
    with open(f"docs/accuracy/{name}/tradeoff.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"accuracy_tables.py: docs/accuracy/{name}/tradeoff.csv has no rows")
    knobs = [c for c in rows[0].keys() if c != "point" and c not in FIXED]
    lines = [f"#### {name}", "",
             "| point | " + " | ".join(knobs) + " | CPU s | wall s | rays | relMSE | RMSE | max abs | front |",
             "|---|" + "---|" * (len(knobs) + 7)]
    for r in rows:
        cells = [r["point"]] + [r[k] for k in knobs] + [
            f"{float(r['cpu_seconds']):.3f}", f"{float(r['wall_seconds']):.3f}", r["rays"],
            significant(r["relmse"], 4), significant(r["rmse"], 4), significant(r["max_abs"], 3),
            "**yes**" if r["pareto"] == "1" else ""]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main():
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    note, ladders = sys.argv[1], sys.argv[2:]
    path = "docs/ACCURACY.md"
    text = open(path).read()
    if HEADING not in text:
        raise SystemExit(f"accuracy_tables.py: {path} has no '{HEADING}' section")
    head = text[:text.index(HEADING)]
    body = [HEADING,
            "CSV files: docs/accuracy/NAME/tradeoff.csv; summaries: docs/accuracy/NAME/summary.txt. "
            "These tables are written from the CSV files by tests/bench/accuracy_tables.py. " + note,
            ""]
    body += [table(name) for name in ladders]
    open(path, "w").write(head + "\n".join(body))


if __name__ == "__main__":
    main()
