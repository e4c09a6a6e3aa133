#!/usr/bin/env python3
"""Turns criterion's results (target/criterion) into the markdown tables of BENCHMARKS.md.

Usage: cargo bench -p robots --bench kinematics && python3 scripts/bench_table.py
Prints markdown on stdout: median times in ns and generated-vs-interpreter ratios, all
from the same run.
"""
import json
import pathlib
import sys

root = pathlib.Path(__file__).resolve().parent.parent / "target" / "criterion"
results = {}
for bench in root.glob("**/new/benchmark.json"):
    meta = json.loads(bench.read_text())
    est = json.loads((bench.parent / "estimates.json").read_text())
    group = meta["group_id"]
    name = meta.get("function_id") or meta.get("value_str")
    if meta.get("value_str") and not meta.get("function_id"):
        name = meta["value_str"]
    results[(group, name)] = est["median"]["point_estimate"]

if not results:
    sys.exit("no criterion results under target/criterion: run the benchmark first")

robots = sorted({g.split("/", 1)[1] for g, _ in results if g.startswith("fk/")})
print("| robot | FK gen (ns) | FK interp (ns) | FK ratio | J gen (ns) | J interp (ns) | J ratio | J+det gen (ns) | J+det interp, LU (ns) | J+det ratio |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for r in robots:
    cells = [r]
    for kind in ("fk", "jacobian", "jacobian+det"):
        g = results.get((f"{kind}/{r}", "generated"))
        i = results.get((f"{kind}/{r}", "interpreter"))
        if g is None or i is None:
            cells += ["–", "–", "–"]
        else:
            cells += [f"{g:.1f}", f"{i:.1f}", f"{i / g:.1f}×"]
    print("| " + " | ".join(cells) + " |")

ref = {n: results.get(("fk-puma560-reference", n)) for n in ("hand-written", "generated-inherent", "sin_cos-x6")}
gen_trait = results.get(("fk/puma560", "generated"))
interp = results.get(("fk/puma560", "interpreter"))
if all(ref.values()):
    print()
    print("| PUMA 560 FK | median (ns) | vs hand-written |")
    print("|---|---:|---:|")
    print(f"| hand-written (Craig's closed form) | {ref['hand-written']:.1f} | 1.00× |")
    print(f"| generated, inherent `fk_array` | {ref['generated-inherent']:.1f} | {ref['generated-inherent'] / ref['hand-written']:.2f}× |")
    if gen_trait:
        print(f"| generated, through `dyn Kinematics` (Matrix4) | {gen_trait:.1f} | {gen_trait / ref['hand-written']:.2f}× |")
    if interp:
        print(f"| interpreter | {interp:.1f} | {interp / ref['hand-written']:.2f}× |")
    print(f"| six `sin_cos` alone | {ref['sin_cos-x6']:.1f} | {ref['sin_cos-x6'] / ref['hand-written']:.2f}× |")

scan_rows = sorted({g.split("/", 1)[1] for g, _ in results if g.startswith("scan-paper-grid/")})
if scan_rows:
    print()
    print("| paper cylindrical grid, 3,672,360 dets, all cores | generated (s) | interpreter (s) | ratio | generated dets/s |")
    print("|---|---:|---:|---:|---:|")
    for r in scan_rows:
        g = results.get((f"scan-paper-grid/{r}", "generated"))
        i = results.get((f"scan-paper-grid/{r}", "interpreter"))
        if g and i:
            print(f"| {r} | {g / 1e9:.3f} | {i / 1e9:.3f} | {i / g:.1f}× | {3672360 / (g / 1e9):.3g} |")
det = {n: results.get(("det-per-core/cylindrical1-duj", n)) for n in ("generated", "interpreter")}
if all(det.values()):
    print()
    print("| determinant, one core, cylindrical1-duj | ns/det | dets/s | ratio |")
    print("|---|---:|---:|---:|")
    print(f"| generated | {det['generated']:.1f} | {1e9 / det['generated']:.3g} | {det['interpreter'] / det['generated']:.1f}× |")
    print(f"| interpreter (LU) | {det['interpreter']:.1f} | {1e9 / det['interpreter']:.3g} | 1.0× |")
