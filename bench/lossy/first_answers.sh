#!/usr/bin/env bash
# Pose search (match) and DTW selection (select) on CMU subject 6 stored lossless and lossy:
# the same first answers, or where and by how much they differ (issue 27). Features are computed
# from the stored numbers (`features --all`), so the lossy database's come from decoded poses.
#   bench/lossy/first_answers.sh [MOCAPDB] [DATA] [COMPRESSION]
set -euo pipefail
mocapdb="${1:-build/cli/mocapdb}"
data="${2:-../shared/data}"
compression="${3:-lossy:0.01cm}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for kind in none "$compression"; do
  db="$work/${kind%%:*}.mocapdb"
  "$mocapdb" import "$db" "$data"/bvh/cmu-iclone/006/*.bvh --compress "$kind" --no-features >/dev/null
  "$mocapdb" features "$db" --all >/dev/null
  "$mocapdb" annotate "$db" "$data"/annotations/cmu06/eaf/*.eaf >/dev/null
done
same=0
total=0
for after in 006_01@100 006_02@100 006_03@100 006_04@100 006_05@100 006_06@100 006_07@100 006_08@100 006_09@50 006_10@100 006_11@100 006_12@100 006_14@100 006_15@100; do
  for command in "match --k 1" "select --query Dribble=ForwardD --pick best" \
                 "select --query Dribble=StillD --pick best"; do
    a="$("$mocapdb" $command "$work/none.mocapdb" --after "$after" --json 2>&1 || true)"
    b="$("$mocapdb" $command "$work/lossy.mocapdb" --after "$after" --json 2>&1 || true)"
    total=$((total + 1))
    first_a="$(python3 -c 'import json,sys; d=json.loads(sys.argv[1]); m=(d.get("matches") or [d.get("chosen") or d])[0]; print(m.get("key"), m.get("frame", m.get("start_frame")), m.get("cost", m.get("distance")))' "$a" 2>/dev/null || echo "$a" | head -c 200)"
    first_b="$(python3 -c 'import json,sys; d=json.loads(sys.argv[1]); m=(d.get("matches") or [d.get("chosen") or d])[0]; print(m.get("key"), m.get("frame", m.get("start_frame")), m.get("cost", m.get("distance")))' "$b" 2>/dev/null || echo "$b" | head -c 200)"
    case "$first_a" in
      006_*) if [ "${first_a% *}" = "${first_b% *}" ]; then same=$((same + 1)); fi ;;
      *) total=$((total - 1)) ;;  # not a valid request (the same error from both)
    esac
    printf '| %s | %s | %s | %s |\n' "$command" "$after" "$first_a" "$first_b"
  done
done
echo "same first answer: $same of $total"
