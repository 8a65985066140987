#!/usr/bin/env bash
# Slurm, for real: installs and starts a single-node Slurm from Debian's packages (munge,
# slurmctld, slurmd), submits scripts/slurm_sweep.sbatch as a 4-task job array of a tiny sweep
# (tests/runner/slurm_tiny_sweep.yaml: 4 runs of a few seconds), waits for it and checks that
# the table of its results equals the same sweep run locally — and that `vantage table LOCAL
# SLURM` merges both without a conflict. The same check for the GNU parallel recipe in the
# sbatch script's header.
#
#   scripts/test_slurm.sh            (root or sudo; uses build/release/experiments/vantage)
#
# Exit 0 with "test_slurm: PASSED"; exit 1 with "test_slurm: FAILED: ..." on a mismatch; exit 0
# with "test_slurm: SKIPPED: <reason>" where a Slurm cluster cannot be started here (no root,
# no packages, daemons that do not come up, e.g. in a restricted container). The parallel check
# runs even when Slurm is skipped. VANTAGE_BIN overrides the binary. Daemons started here are
# stopped again (by their pid files); an already running Slurm is used as it is.
set -uo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
start=$(date +%s)
vantage=$(realpath "${VANTAGE_BIN:-build/release/experiments/vantage}")
sweep=tests/runner/slurm_tiny_sweep.yaml
work=${VANTAGE_SLURM_WORK:-$root/build/slurm_test}
table_args=(--layout custom --group-by planner.name --metrics ape_rmse,ape_mean,ape_max,frames,keyframes,map_points)
log() { echo "test_slurm: $*"; }
fail() { log "FAILED: $*"; exit 1; }
[ -x "$vantage" ] || fail "no vantage binary at $vantage (build first or set VANTAGE_BIN)"
rm -rf "$work"; mkdir -p "$work"

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then SUDO="sudo -n"; fi
fi
can_root() { [ "$(id -u)" -eq 0 ] || [ -n "$SUDO" ]; }

install_missing() {
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  can_root || return 1
  log "installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" \
    >"$work/apt.log" 2>&1 || { $SUDO apt-get update -qq >/dev/null 2>&1 &&
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
      "${missing[@]}" >>"$work/apt.log" 2>&1; }
}

table_of() { "$vantage" table "$@" "${table_args[@]}"; }

# ---------------------------------------------------------------- the local reference
log "local sweep: $sweep"
"$vantage" sweep "$sweep" --jobs 2 --out "$work/local" >"$work/local.log" 2>&1 ||
  { cat "$work/local.log"; fail "local sweep failed"; }
table_of "$work/local" >"$work/local.table" || fail "vantage table on the local sweep failed"
nruns=$(ls "$work/local/runs" | wc -l)
[ "$nruns" -eq 4 ] || fail "local sweep wrote $nruns run records, expected 4"

compare_with_local() {  # name dir
  local name=$1 dir=$2
  table_of "$dir" >"$work/$name.table" || fail "vantage table on the $name results failed"
  diff -u "$work/local.table" "$work/$name.table" || fail "$name table differs from the local one"
  diff <(ls "$work/local/runs") <(ls "$dir/runs") || fail "$name run ids differ from the local ones"
  # The table rounds; the records must agree exactly apart from host, wall time and timing
  # metrics (results.h IsTimingMetric: "time" in the name and "_ms" at its end).
  python3 - "$work/local/runs" "$dir/runs" <<'PY' || fail "$name records differ from the local ones"
import json, os, sys
def load(d):
    out = {}
    for f in sorted(os.listdir(d)):
        r = json.load(open(os.path.join(d, f)))
        for k in ("host", "wall_time_seconds"):
            r.pop(k, None)
            r.get("provenance", {}).pop(k, None)
        r["metrics"] = {k: v for k, v in r.get("metrics", {}).items()
                        if not ("time" in k and k.endswith("_ms"))}
        out[f] = r
    return out
a, b = load(sys.argv[1]), load(sys.argv[2])
bad = [f for f in a if a[f] != b.get(f)]
for f in bad:
    print("differs:", f)
sys.exit(1 if bad or a.keys() != b.keys() else 0)
PY
  table_of "$work/local" "$dir" >"$work/merged_$name.table" 2>"$work/merged_$name.err" ||
    { cat "$work/merged_$name.err"; fail "merging local and $name results reports a conflict"; }
  diff -u "$work/local.table" "$work/merged_$name.table" || fail "merged table differs"
  log "$name: the 4 run ids, their records (timing aside) and the table equal the local sweep; merged table OK"
}

# ---------------------------------------------------------------- GNU parallel recipe
# The recipe of the sbatch header, with 4 shards.
if install_missing parallel && command -v parallel >/dev/null 2>&1; then
  parallel --will-cite -j 2 "$vantage" sweep "$sweep" --shard {}/4 --out "$work/parallel" \
    ::: 0 1 2 3 >"$work/parallel.log" 2>&1 || { cat "$work/parallel.log"; fail "GNU parallel recipe failed"; }
  compare_with_local parallel "$work/parallel"
  parallel_status=PASSED
else
  log "GNU parallel not available (cannot install): parallel check SKIPPED"
  parallel_status=SKIPPED
fi

skip() {
  log "Slurm SKIPPED: $* (parallel check: $parallel_status; $(($(date +%s) - start)) s)"
  cleanup
  exit 0
}

# ---------------------------------------------------------------- single-node Slurm
started=()
cleanup() {
  for pidfile in "${started[@]}"; do
    [ -f "$pidfile" ] && $SUDO kill "$(cat "$pidfile")" 2>/dev/null
  done
  started=()
}
trap cleanup EXIT

can_root || skip "needs root or passwordless sudo to install and start Slurm"
install_missing munge slurmctld slurmd slurm-client || skip "cannot install munge/slurm packages (see $work/apt.log)"

if ! sinfo -h >/dev/null 2>&1; then
  # munge: a key and a running munged.
  if [ ! -s /etc/munge/munge.key ]; then
    $SUDO mungekey --create >/dev/null 2>&1 || $SUDO /usr/sbin/create-munge-key -f >/dev/null 2>&1 ||
      skip "cannot create a munge key"
    $SUDO chown munge:munge /etc/munge/munge.key; $SUDO chmod 400 /etc/munge/munge.key
  fi
  if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    $SUDO mkdir -p /run/munge && $SUDO chown munge:munge /run/munge
    $SUDO runuser -u munge -- /usr/sbin/munged --pid-file=/run/munge/munged.pid >/dev/null 2>&1 ||
      skip "munged does not start"
    started+=(/run/munge/munged.pid)
    sleep 1
    munge -n 2>/dev/null | unmunge >/dev/null 2>&1 || skip "munge does not authenticate"
  fi
  # slurm.conf with the node's real CPUs and memory (as slurmd -C reports them).
  host=$(hostname -s)
  node_line=$(slurmd -C 2>/dev/null | head -1)
  case "$node_line" in NodeName=*) ;; *) skip "slurmd -C cannot describe this node";; esac
  conf_dir=/etc/slurm
  $SUDO mkdir -p $conf_dir /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
  $SUDO tee $conf_dir/slurm.conf >/dev/null <<CONF
# Written by vantage scripts/test_slurm.sh: a single-node test cluster.
ClusterName=vantage-test
SlurmctldHost=$host
AuthType=auth/munge
SlurmUser=root
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
$node_line State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  log "slurm.conf node: $node_line"
  $SUDO slurmctld >"$work/slurmctld.out" 2>&1 || skip "slurmctld does not start (see /var/log/slurm/slurmctld.log)"
  started+=(/run/slurmctld.pid)
  $SUDO slurmd >"$work/slurmd.out" 2>&1 || skip "slurmd does not start (see /var/log/slurm/slurmd.log)"
  started+=(/run/slurmd.pid)
fi
idle=0
for _ in $(seq 1 30); do
  if sinfo -h -o '%t' 2>/dev/null | grep -qE '^(idle|mix)'; then idle=1; break; fi
  sleep 1
done
[ $idle -eq 1 ] || skip "the Slurm node does not become idle ($(sinfo -h -o '%t %E' 2>&1 | head -1))"

log "submitting a 4-task array"
submit_dir=$(mktemp -d "$work/submit.XXXX")
# Submitted from another directory on purpose: --chdir makes paths resolve against the
# repository (the sbatch header documents this), VANTAGE_BIN names the binary.
(cd "$submit_dir" && VANTAGE_BIN="$vantage" sbatch --wait --array=0-3 --chdir="$root" \
   --output="$work/slurm-%A_%a.out" "$root/scripts/slurm_sweep.sbatch" "$sweep" "$work/slurm") \
  >"$work/sbatch.log" 2>&1
rc=$?
if [ $rc -ne 0 ]; then
  cat "$work/sbatch.log" "$work"/slurm-*.out 2>/dev/null | tail -20
  fail "the Slurm array failed (sbatch exit $rc)"
fi
compare_with_local slurm "$work/slurm"
log "PASSED (Slurm array and GNU parallel: $parallel_status; $(($(date +%s) - start)) s)"
