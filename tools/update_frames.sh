#!/usr/bin/env bash
# Re-render the README's frames into assets/ and paste them into README.md
# (between the <!-- frame: FILE --> markers). The tests check both.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q
./target/release/onejoc render parts/right_triangle.toml --step 4 --size 100x32 > assets/triangle_step4_catch.txt
./target/release/onejoc render parts/octagon.toml --step 1 --size 100x32 > assets/octagon_step1.txt
./target/release/onejoc render parts/right_triangle.toml --step 3 --push-view 2 --size 100x32 > assets/triangle_push_view.txt
./target/release/onejoc render tests/parts/triangle_moved_vertex.toml --plan plans/right_triangle.toml --step 2 --size 80x24 > assets/debugger_80x24.txt
./target/release/onejoc render tests/parts/triangle_moved_vertex.toml --plan plans/right_triangle.toml --step 4 --size 120x40 > assets/debugger_120x40.txt
./target/release/onejoc render --plan plans/octagon.toml --trial 2542264813216185 --step 8 --phase 0.3 --size 100x32 > assets/trial_octagon_step8.txt
./target/release/onejoc render parts/half_turn.toml --belt-speed 2 --fence-length 310 --ignore-reach --step 4 --phase 0.9 --size 100x32 > assets/reach_fixed.txt
./target/release/onejoc render parts/half_turn.toml --belt-speed 2 --fence-length 310 --rolling-pivot 35 --step 4 --phase 0.9 --size 100x32 > assets/reach_rolling.txt
python3 - <<'PY'
import re
r = open("README.md").read()
# Each frame block: a marker, a text fence (optionally opening with the
# "$ onejoc ..." line that made it), the frame, the closing fence.
def fill(m):
    path, body = m.group(1), m.group(2)
    prefix = body.split("\n", 1)[0] + "\n" if body.startswith("$ ") else ""
    frame = open(path).read().rstrip("\n")
    return f"<!-- frame: {path} -->\n```text\n{prefix}{frame}\n```\n<!-- /frame -->"
r = re.sub(r"<!-- frame: (\S+) -->\n```text\n(.*?)```\n<!-- /frame -->", fill, r, flags=re.S)
open("README.md", "w").write(r)
PY
./target/release/onejoc export parts/right_triangle.toml --out assets/triangle --force > /dev/null
./target/release/onejoc export parts/right_triangle.toml --design --out assets/design --force > /dev/null
