#!/usr/bin/env bash
# A sweep of the salvage system as a Slurm job array on a real single-node Slurm (munged,
# slurmctld, slurmd from a configuration in a temporary folder), against the same sweep run
# locally:
#   1. the local sweep (reference);
#   2. `slurm submit` of the same cases; one array task is cancelled while it runs
#      (`scancel <job>_<i>`); `slurm wait` reports it, `sweep gather` must name that case as
#      missing, write no summary and print the resubmit command;
#   3. that command is run (the one case alone), then `slurm wait` and `sweep gather`: the
#      summary and every result CSV must equal the local ones byte for byte.
# The daemons' PIDs are recorded and they are stopped by PID on exit, also on failure; their
# logs are shown when the test fails (PMIx and MailProg errors in them are harmless).
# Needs root (munged runs as user munge, slurmd as root) and the Debian packages slurm-wlm and
# munge (the set-up installs them); without them it prints SKIP and the reason.
#
# usage: tests/shell/slurm_cluster.sh <sahc-master binary> <packaged FMU folder>
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/lib.sh"
MASTER=${1:?usage: slurm_cluster.sh <sahc-master> <fmu dir>}
FMU_DIR=${2:?usage: slurm_cluster.sh <sahc-master> <fmu dir>}
MASTER="$(cd "$(dirname "$MASTER")" && pwd)/$(basename "$MASTER")"

skip() { echo "SKIP (Slurm cluster test): $*"; exit 0; }
fail() { echo "FAIL (Slurm cluster test): $*"; exit 1; }

[ "$(id -u)" = 0 ] || skip "not root: munged must run as user munge and slurmd as root"
if ! has_slurm_cluster_tools; then
    command -v apt-get >/dev/null 2>&1 || skip "no apt-get to install slurm-wlm and munge"
    skip "slurm-wlm / munge not installed (scripts/lib.sh ensure_system_packages installs them)"
fi
id munge >/dev/null 2>&1 || skip "no user munge (the munge package creates it)"
[ -x "$MASTER" ] || fail "$MASTER: no sahc-master binary"
[ -f "$FMU_DIR/barge_motion.fmu" ] || fail "$FMU_DIR: no packaged FMUs (cargo xtask package)"
export PATH="$PATH:/usr/sbin:/sbin"

T="$(mktemp -d)"
chmod 755 "$T"
declare -a PIDS=()
cleanup() {
    local rc=$? i
    for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do
        kill "${PIDS[i]}" 2>/dev/null
    done
    for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do
        # slurmd / slurmctld / munged end within seconds of SIGTERM; KILL what is left after 10 s
        for _ in $(seq 50); do kill -0 "${PIDS[i]}" 2>/dev/null || break; sleep 0.2; done
        kill -0 "${PIDS[i]}" 2>/dev/null && kill -KILL "${PIDS[i]}" 2>/dev/null
        wait "${PIDS[i]}" 2>/dev/null
    done
    if [ $rc -ne 0 ]; then
        for f in "$T"/munged.out "$T"/slurmctld.log "$T"/slurmd.log; do
            [ -f "$f" ] && { echo "--- tail of $f"; tail -n 15 "$f"; }
        done
    fi
    rm -rf "$T"
    exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# munged: as user munge, its own key, socket, pid, log and seed in $T/munge (and /run/munge,
# which munged wants to exist)
mkdir -p /run/munge "$T/munge"
chown munge:munge /run/munge "$T/munge"
chmod 711 "$T/munge"
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chown munge:munge "$T/munge/munge.key"
chmod 400 "$T/munge/munge.key"
SOCK="$T/munge/munge.socket"
t_start=$(date +%s%N)
command -v setpriv >/dev/null 2>&1 || skip "no setpriv (util-linux) to start munged as user munge"
# setpriv execs munged (no process in between), so $! is munged's own PID
setpriv --reuid=munge --regid=munge --init-groups munged --foreground --key-file="$T/munge/munge.key" --socket="$SOCK" \
    --pid-file="$T/munge/munged.pid" --log-file="$T/munge/munged.log" \
    --seed-file="$T/munge/munged.seed" > "$T/munged.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 100); do [ -S "$SOCK" ] && break; sleep 0.05; done
[ -S "$SOCK" ] || fail "munged did not create $SOCK"

H="$(hostname -s)"
PORT=$((20000 + RANDOM % 20000))
mkdir -p "$T/state" "$T/spool"
export SLURM_CONF="$T/slurm.conf"
cat > "$SLURM_CONF" <<EOF
ClusterName=sahc-test
SlurmctldHost=$H(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCK
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
NodeName=$H NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -f "$SLURM_CONF" > "$T/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D -f "$SLURM_CONF" > "$T/slurmd.out" 2>&1 &
PIDS+=($!)
ready=""
for _ in $(seq 300); do
    if [ "$(sinfo -h -o %T 2>/dev/null)" = idle ]; then ready=1; break; fi
    sleep 0.1
done
[ -n "$ready" ] || fail "the node did not become idle within 30 s: $(sinfo 2>&1)"
ms=$((($(date +%s%N) - t_start) / 1000000))
printf 'cluster idle %d.%03d s after munged started (%s CPUs, one node, partition test)\n' \
    $((ms / 1000)) $((ms % 1000)) "$(nproc)"

# the sweep: predictor_kalman salvage system as one .ssp on the "shared" filesystem ($T/work),
# six seeds; case 5 runs longest so that it is still running when it is cancelled
W="$T/work"
mkdir -p "$W"
cd "$W" || fail "cd $W"
"$MASTER" pack "$REPO/examples/salvage/predictor_kalman.ssd" --fmu-dir "$FMU_DIR" --output salvage.ssp \
    || fail "sahc-master pack"
write_sweep() { # write_sweep <file> <output folder>
    {
        printf 'system = "salvage.ssp"\nstop = 20.0\noutput_dir = "%s"\n' "$2"
        printf 'record = ["wreck.heave", "wreck.pitch", "barge.heave"]\nrecord_every = 20\n'
        printf 'seed_variables = ["barge.seed"]\n'
        for i in 1 2 3 4 5 6; do
            printf '\n[[case]]\nname = "seed%s"\nseed = %s\n' "$i" "$i"
            [ "$i" = 6 ] && printf 'stop = 3000.0\n'
        done
    } > "$1"
}
write_sweep local.toml local-out
write_sweep cluster.toml cluster-out
t0=$SECONDS
"$MASTER" sweep local.toml --threads "$(nproc)" || fail "local sweep"
echo "local sweep: $((SECONDS - t0)) s"

t0=$SECONDS
job="$("$MASTER" slurm submit cluster.toml --time 10 --cpus-per-task 1)" || fail "slurm submit"
echo "submitted job $job"
state=""
for _ in $(seq 1200); do
    state="$(squeue -h -j "${job}_5" -o %T 2>/dev/null)"
    [ "$state" = RUNNING ] && break
    sleep 0.1
done
[ "$state" = RUNNING ] || fail "array task ${job}_5 never ran (state '$state')"
sleep 0.3
scancel "${job}_5" || fail "scancel ${job}_5"
echo "cancelled ${job}_5 while it ran"
"$MASTER" slurm status "$job" || fail "slurm status $job"
"$MASTER" slurm wait "$job" --poll 0.5 --timeout 300 > "$T/wait1.out" 2> "$T/wait1.err"
rc=$?
cat "$T/wait1.err" "$T/wait1.out"
[ $rc = 3 ] || fail "slurm wait after the cancel: exit $rc, expected 3 (a task did not complete)"
grep -q "${job}_5 CANCELLED" "$T/wait1.err" || fail "slurm wait does not name ${job}_5 CANCELLED"
"$MASTER" sweep gather cluster-out 2> "$T/gather1.err"
rc=$?
echo "--- sweep gather after the cancel (exit $rc):"
cat "$T/gather1.err"
echo "---"
[ $rc = 4 ] || fail "sweep gather with a cancelled case: exit $rc, expected 4"
grep -Eq '^ +missing +5 +seed6:' "$T/gather1.err" || fail "gather does not name case 5 (seed6) missing"
[ "$(grep -Ec '^ +(missing|failed|torn) ' "$T/gather1.err")" = 1 ] || fail "gather names other cases too"
[ ! -e cluster-out/sweep-summary.json ] || fail "gather wrote a summary of an incomplete sweep"
resubmit="$(grep -A1 '^resubmit only these cases with:' "$T/gather1.err" | tail -n 1 | sed 's/^ *//')"
case "$resubmit" in
    "sahc-master slurm submit $W/cluster.toml --cases 5"*) ;;
    *) fail "resubmit command: '$resubmit'" ;;
esac
job2="$(eval "\"\$MASTER\"${resubmit#sahc-master}")" || fail "resubmission: $resubmit"
echo "resubmitted case 5 alone: job $job2"
"$MASTER" slurm wait "$job2" --poll 0.5 --timeout 300 || fail "slurm wait $job2"
"$MASTER" sweep gather cluster-out || fail "sweep gather after the resubmission"
echo "cluster sweep (submit, cancel, gather, resubmit, gather): $((SECONDS - t0)) s"

if cmp local-out/sweep-summary.json cluster-out/sweep-summary.json; then
    echo "byte-equal: cluster-out/sweep-summary.json = local-out/sweep-summary.json ($(wc -c < local-out/sweep-summary.json) bytes)"
else
    diff local-out/sweep-summary.json cluster-out/sweep-summary.json | head -20
    fail "gathered summary differs from the local sweep's"
fi
for i in 1 2 3 4 5 6; do
    cmp "local-out/seed$i.csv" "cluster-out/seed$i.csv" || fail "seed$i.csv differs"
done
echo "byte-equal: all 6 result CSVs"
echo "PASS (Slurm cluster test)"
