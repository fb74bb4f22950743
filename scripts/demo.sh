#!/usr/bin/env bash
# The main job on the bundled data (grows with the fitting/report issues).
set -euo pipefail
exe=${1:-build/bin/hrimpact}
printf "%-6s %6s %6s %12s %14s %12s\n" model h_mm a peak_F_N max_disp_mm F_end_N
for model in pmla human; do
  if [ $model = pmla ]; then depths="5 10 15 20 25 30"; else depths="10 20 30"; fi
  for h in $depths; do
    for a in 1 2 3 4 5; do
      "$exe" simulate --model $model --depth ${h}mm --decel $a --metrics-json |
        python3 -c 'import json,sys; m=json.load(sys.stdin); print("%-6s %6.0f %6.0f %12.3f %14.3f %12.3f"%(m["model"],m["depth"]*1e3,m["decel"],m["peak_force"],m["max_disp"]*1e3,m["final_force"]))'
    done
  done
done
