#!/usr/bin/env bash
# A small sweep through tools/slurm on a single-node Slurm cluster started here: munged,
# slurmctld and slurmd from Debian's munge and slurm-wlm (installed through apt when missing),
# a generated slurm.conf in a temporary folder, private ports and sockets. The merged log must
# hold every run and equal the unsharded sweep (timing fields aside). Exit 77 (CTest SKIP) where
# Slurm cannot be installed or started; every daemon started here is stopped on the way out.
#   bench_slurm_test.sh REARRANGE SOURCE_DIR
set -uo pipefail
bin="$1" src="$2"
skip() { echo "SKIP: $*"; exit 77; }

[ "$(id -u)" -eq 0 ] || skip "needs root to run slurmd and munged"
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
  export DEBIAN_FRONTEND=noninteractive
  timeout 300 apt-get install -y --no-install-recommends slurm-wlm munge >/dev/null 2>&1 ||
    { timeout 120 apt-get update >/dev/null 2>&1 &&
      timeout 300 apt-get install -y --no-install-recommends slurm-wlm munge >/dev/null 2>&1; } ||
    skip "slurm-wlm and munge cannot be installed"
fi
command -v python3 >/dev/null || skip "python3 is needed to compare the logs"

tmp="$(mktemp -d /tmp/rearrange-slurm-XXXXXX)"
pids=()
cleanup() {
  scancel --quiet --full -u root >/dev/null 2>&1 || true
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$tmp"/*.log "$tmp"/out/slurm-*.out; do [ -f "$f" ] && { echo "== $f"; tail -20 "$f"; }; done; exit 1; }

# munge: a fresh key and a private socket
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/out"
chmod 700 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
socket="$tmp/munge/munge.socket"
munged --foreground --force --key-file="$tmp/munge/munge.key" --socket="$socket" \
  --pid-file="$tmp/munge/munged.pid" --seed-file="$tmp/munge/seed" --log-file="$tmp/munged.log" \
  >"$tmp/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done
[ -S "$socket" ] || skip "munged did not start: $(tail -3 "$tmp/munged.log" 2>/dev/null)"

# a single-node cluster on private ports
host="$(hostname -s)"
port=$((20000 + $$ % 20000))
cpus="$(nproc)"
cat >"$tmp/slurm.conf" <<CONF
ClusterName=rearrangetest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=YES
CONF
export SLURM_CONF="$tmp/slurm.conf"
slurmctld -D -i -f "$SLURM_CONF" >"$tmp/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$host" >"$tmp/slurmd.out" 2>&1 &
pids+=($!)
up=""
for _ in $(seq 60); do
  state="$(sinfo -h -n "$host" -o %t 2>/dev/null)"
  case "$state" in idle*|mix*|alloc*) up=1; break ;; esac
  sleep 0.5
done
[ -n "$up" ] || skip "slurm did not start (node state '${state:-none}'): $(tail -3 "$tmp/slurmd.log" 2>/dev/null)"

# the sweep: lattice Fig. 6 at its smoke size, in three shards, then the merge job
spec="$src/scenes/experiments/lattice-fig6.json"
timeout 240 "$src/tools/slurm/submit" "$spec" --size smoke --shards 3 --out "$tmp/out" --bin "$bin" --wait \
  >"$tmp/submit.log" 2>&1 || fail "submit --wait failed: $(cat "$tmp/submit.log")"
grep -q '^array [0-9]' "$tmp/submit.log" || fail "no array job id"
for i in 1 2 3; do [ -s "$tmp/out/shard-$i-of-3.jsonl" ] || fail "shard $i wrote no log"; done
[ -s "$tmp/out/merged.jsonl" ] || fail "the merge step wrote no log"

"$bin" bench "$spec" --size smoke -o "$tmp/all.jsonl" >/dev/null 2>&1 || fail "unsharded sweep failed"
python3 - "$tmp/out/merged.jsonl" "$tmp/all.jsonl" <<'PY' || fail "merged log differs from the unsharded one"
import json, sys
timing = {"time_to_first_s", "time_to_best_s", "planning_time_s", "trace_s", "peak_rss_mib"}
def rows(path):
    lines = [json.loads(l) for l in open(path)]
    head, body = lines[0], lines[1:]
    assert head["runs_total"] == len(body), (path, head["runs_total"], len(body))
    return sorted(({k: v for k, v in r.items() if k not in timing} for r in body), key=lambda r: r["key"])
merged, alone = rows(sys.argv[1]), rows(sys.argv[2])
assert merged == alone, "rows differ"
assert all(r["valid"] for r in merged if r["status"] == "solved")
print(f"merged {len(merged)} runs from 3 shards; equal to the unsharded sweep")
PY
echo "PASS"
