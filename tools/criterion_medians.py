#!/usr/bin/env python3
"""Print the median of every criterion benchmark under target/criterion."""
import json, pathlib

root = pathlib.Path("target/criterion")
rows = []
for est in sorted(root.glob("**/new/estimates.json")):
    name = str(est.parent.parent.relative_to(root))
    med = json.loads(est.read_text())["median"]["point_estimate"]  # ns
    unit, div = ("ms", 1e6) if med >= 1e6 else ("µs", 1e3)
    rows.append(f"| {name} | {med / div:.3f} {unit} |")
print("| benchmark | median |\n|---|---|")
print("\n".join(rows))
