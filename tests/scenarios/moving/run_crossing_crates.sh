#!/bin/bash
# The crossing crate at 0.5, 1.0 and 1.5 m/s, closed loop, with and without the planner's motion prediction
# (docs/BENCHMARKS.md, "Moving obstacles"). Usage: tests/scenarios/moving/run_crossing_crates.sh OUT_DIR
set -eu
out="${1:?usage: $0 OUT_DIR}"
cd "$(dirname "$0")/../../.."
mkdir -p "$out"
echo "motion_prediction: false" >"$out/no_prediction.yaml"
for v in 0_5 1_0 1_5; do
  for mode in prediction no_prediction; do
    cfg=()
    [ "$mode" = no_prediction ] && cfg=(--planner-config "$out/no_prediction.yaml")
    ./replan run "tests/scenarios/moving/crossing_crate_$v.yaml" --json "$out/${v}_$mode.json" "${cfg[@]}" \
      >"$out/${v}_$mode.log" 2>&1 || true
  done
done
/usr/bin/python3 - "$out" <<'EOF2'
import json, sys
print("| crate speed | prediction | reached goal | fell | contacts | time to goal | committed steps saved / lost | replanning latency p50 / max (samples) | warning time min / p50 / max (samples) |")
print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
for v in ["0_5", "1_0", "1_5"]:
    for mode in ["prediction", "no_prediction"]:
        r = json.load(open("%s/%s_%s.json" % (sys.argv[1], v, mode)))
        lat, warn = r["replan_latency_ms"], r["warning_time_s"]
        print("| %s m/s | %s | %s | %s | %d | %s | %s / %s | %s (%d) | %s (%d) |" % (
            v.replace("_", "."), "on" if mode == "prediction" else "off", "yes" if r["reached_goal"] else "no",
            "yes" if r["fell"] else "no", r["robot_obstacle_contacts"],
            "%.1f s" % r["time_to_goal_s"] if r["time_to_goal_s"] is not None else "-",
            r["committed_steps_saved"], r["committed_steps_lost"],
            "%.0f / %.0f ms" % (lat["p50"], lat["max"]) if r["replan_latency_samples"] else "-",
            r["replan_latency_samples"],
            "%.2f / %.2f / %.2f s" % (warn["min"], warn["p50"], warn["max"]) if r["warning_time_samples"] else "-",
            r["warning_time_samples"]))
EOF2
