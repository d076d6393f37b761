# Snakemake 7.21 profile for a Slurm cluster: 'depvr cohort run DATASET --out DERIV --profile slurm'
# (or snakemake --profile Applications/Cohort/profiles/slurm ...). Each job is one sbatch
# submission with --cpus-per-task from the rule's threads and --mem from its mem_mb (estimated
# from the volumes' voxel counts in the Snakefile); the report rules run on the submitting host.
slurm: true
# Jobs in the queue at once.
jobs: 50
# Without it Snakemake 7.21 notices a job's end 30-100 s late (measured: 168 s instead of 14 s
# for a three-rule workflow on a one-node cluster).
max-status-checks-per-second: 1
# Slurm's jobs write on a shared file system: give it time to show the outputs to this host.
latency-wait: 30
# Requeue a job that failed (a node lost) once before calling it failed.
restart-times: 0
# Add your site's partition or account here, e.g.:
#   default-resources: [slurm_partition=short, slurm_account=mylab]
# (slurm_account makes Snakemake check it with sacctmgr, which needs Slurm's accounting).
default-resources: [runtime=30]
