#!/usr/bin/env bash
# The cohort through Slurm (issue 25): a one-node cluster on localhost (slurm-cluster.sh: munge,
# slurmctld, slurmd under WORK/cluster, stopped by PID on any exit), the fixture's 3-subject cohort
# run with the shipped profile (Snakemake 7.21's --slurm executor), then:
#  - every non-local job went through Slurm: one Slurm job log per job, and scontrol knows each
#    job as COMPLETED;
#  - the outputs equal the local run's (cohort-local-test.sh's run A) byte for byte
#    (compare_outputs.py: logs/, report.html and the sidecars' timing keys aside).
# Exit 77 (skipped) when not root or Slurm/munge are not installed.
# Usage: cohort-slurm-test.sh DEPVR DATA LOCAL_WORK WORK SOURCE_DIR
set -euo pipefail
depvr=${1:?}; data=${2:?}; local=${3:?}; work=${4:?}; here=${5:?}/Testing/cohort
export PATH=$PATH:/usr/sbin
if [[ $(id -u) -ne 0 ]]; then echo "skipped: the test cluster runs as root (SlurmUser=root)"; exit 77; fi
for tool in munged slurmctld slurmd sbatch scontrol snakemake; do
  command -v "$tool" >/dev/null || { echo "skipped: $tool not installed"; exit 77; }
done
[[ -s $local/A/derivatives/depvr/report.html ]] || { echo "FAIL: no local run in $local/A (cohort-local-test.sh)"; exit 1; }
# A run killed by ctest's timeout (SIGKILL: no trap runs) may have left its daemons: stop them by
# the PIDs it recorded before its folder is removed.
if [[ -s $work/cluster-dir ]]; then bash "$here/slurm-cluster.sh" stop "$(cat "$work/cluster-dir")" || true; fi
rm -rf "$work"; mkdir -p "$work"
cluster=$work/cluster
# Socket paths are limited to 108 bytes: a long build path gets a short temporary folder.
scratch=
if [[ ${#cluster} -gt 70 ]]; then cluster=$(mktemp -d /tmp/depvr-slurm.XXXXXX); scratch=$cluster; fi
echo "$cluster" >"$work/cluster-dir"
# And a watchdog outside this shell: if the test is killed, it stops the cluster shortly before
# ctest's 600 s limit would have left it running; a normal exit kills the watchdog first.
( sleep 560; bash "$here/slurm-cluster.sh" stop "$cluster" ) >/dev/null 2>&1 &
watchdog=$!
trap 'kill "$watchdog" 2>/dev/null || true; bash "$here/slurm-cluster.sh" stop "$cluster"; [[ -z $scratch ]] || rm -rf "$scratch"' EXIT
# Eight CPUs declared on the 2-core machine: the test's jobs are tiny and mostly wait.
SLURM_TEST_CPUS=8 bash "$here/slurm-cluster.sh" start "$cluster"
source "$cluster/env"
export USER=${USER:-$(id -un)} # Snakemake 7.21's Slurm executor reads it
start=$(date +%s)
"$depvr" cohort run "$data" --out "$work/S" --cores 2 --profile slurm --scene "$local/scene.json" \
  --register-args "--samples 20000" >"$work/S.log" 2>&1 || { tail -40 "$work/S.log"; exit 1; }
echo "slurm run: $(($(date +%s) - start)) s"
d=$work/S/derivatives/depvr
# 3 subjects x (register, 2 renders, slices, pick); scene, description and report run locally.
expected=15
submitted=$(grep -c "has been submitted with SLURM jobid" "$work/S.log" || true)
logs=$(find "$work/S/.snakemake/slurm_logs" -name '*.log' | wc -l)
[[ $submitted -eq $expected && $logs -eq $expected ]] ||
  { echo "FAIL: $submitted submissions and $logs Slurm job logs, expected $expected"; exit 1; }
ids=$(grep -o "SLURM jobid [0-9]*" "$work/S.log" | awk '{print $3}')
for id in $ids; do
  scontrol show job "$id" | grep -q "JobState=COMPLETED" || { echo "FAIL: Slurm job $id not COMPLETED"; scontrol show job "$id"; exit 1; }
done
grep -l "Finished job 0" "$work/S/.snakemake/slurm_logs"/rule_*/*.log | wc -l | grep -qx "$expected" ||
  { echo "FAIL: not every Slurm job log shows its job finished"; exit 1; }
echo "ok: $expected jobs through Slurm (jobids $(echo $ids | tr '\n' ' '))"
python3 "$here/compare_outputs.py" "$local/A" "$work/S"
echo "ok: the Slurm run's outputs equal the local run's"
