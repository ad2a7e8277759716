//! `catcher study slurm`: a ready Slurm array job for a study — one task per
//! shard (`catcher study shard … --index $SLURM_ARRAY_TASK_ID`), a merge job
//! that waits for the whole array (`--dependency=afterok:<array job>`), and
//! a one-line submit helper. Slurm runs them; catcher only writes them.

use std::path::Path;

use super::error::StudyError;

/// What the scripts need.
#[derive(Debug, Clone)]
pub struct SlurmJob {
    pub study_file: String,
    pub study_name: String,
    /// Array tasks (shards).
    pub array: usize,
    pub partition: Option<String>,
    /// `[D-]HH:MM:SS`.
    pub time: String,
    pub cpus_per_task: usize,
    /// Where the scripts, shard stores and logs go.
    pub out_dir: String,
    /// The store the merge job writes.
    pub db: String,
    /// The catcher binary the tasks call.
    pub catcher: String,
    /// The directory the tasks run in (study paths are relative to it).
    pub workdir: String,
    /// For an optimiser's batch: the store it was proposed into.
    pub from: Option<String>,
}

fn checked_time(t: &str) -> Result<(), StudyError> {
    let (days, clock) = match t.split_once('-') {
        Some((d, c)) => (Some(d), c),
        None => (None, t),
    };
    let parts: Vec<&str> = clock.split(':').collect();
    let digits = |s: &str, max: u32| s.len() == 2 && s.parse::<u32>().is_ok_and(|v| v <= max);
    let ok = days.is_none_or(|d| !d.is_empty() && d.chars().all(|c| c.is_ascii_digit()))
        && parts.len() == 3
        && parts[0].len() >= 2
        && parts[0].parse::<u32>().is_ok()
        && digits(parts[1], 59)
        && digits(parts[2], 59);
    if ok { Ok(()) } else { Err(StudyError::Query(format!("--time: '{t}' is not a Slurm time limit, expected HH:MM:SS or D-HH:MM:SS"))) }
}

/// Single-quotes a value for bash.
fn quoted(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

impl SlurmJob {
    pub fn check(&self) -> Result<(), StudyError> {
        if self.array == 0 || self.array > 100_000 {
            return Err(StudyError::Query(format!("--array: {} tasks, expected 1 to 100000", self.array)));
        }
        if self.cpus_per_task == 0 {
            return Err(StudyError::Query("--cpus-per-task: must be ≥ 1".into()));
        }
        checked_time(&self.time)?;
        if let Some(p) = &self.partition {
            if p.is_empty() || !p.chars().all(|c| c.is_ascii_alphanumeric() || "-_.,".contains(c)) {
                return Err(StudyError::Query(format!("--partition: '{p}' is not a partition name (letters, digits, '-', '_', '.', ',')")));
            }
        }
        Ok(())
    }

    fn header(&self, job: &str) -> String {
        let mut h = format!("#!/bin/bash\n#SBATCH --job-name={job}\n#SBATCH --time={}\n", self.time);
        if let Some(p) = &self.partition {
            h.push_str(&format!("#SBATCH --partition={p}\n"));
        }
        h
    }

    /// The array job: task I runs shard I of N into its own store.
    pub fn array_script(&self) -> String {
        let n = self.array;
        let mut s = self.header(&format!("catcher-{}", self.study_name));
        s.push_str(&format!(
            "#SBATCH --array=0-{}\n#SBATCH --cpus-per-task={}\n#SBATCH --output={}/logs/shard-%a.out\n",
            n - 1,
            self.cpus_per_task,
            self.out_dir
        ));
        s.push_str(&format!(
            "# Shard $SLURM_ARRAY_TASK_ID of {n} of study {name}: its slice of the runs, into its own store\n\
             # (one writer per file, safe on a shared file system). Rerunning a task resumes it.\n\
             set -euo pipefail\ncd {workdir}\nCATCHER=\"${{CATCHER:-{catcher}}}\"\n\
             \"$CATCHER\" study shard {study} --index \"$SLURM_ARRAY_TASK_ID\" --of {n} \\\n    --db {out}/shard-\"$SLURM_ARRAY_TASK_ID\".db --jobs \"${{SLURM_CPUS_PER_TASK:-{cpus}}}\" --quiet{from}\n",
            name = self.study_name,
            workdir = quoted(&self.workdir),
            catcher = self.catcher.replace('"', "\\\""),
            study = quoted(&self.study_file),
            out = quoted(&self.out_dir),
            cpus = self.cpus_per_task,
            from = self.from.as_ref().map_or(String::new(), |f| format!(" --from {}", quoted(f))),
        ));
        s
    }

    /// The merge job, run once the whole array succeeded.
    pub fn merge_script(&self) -> String {
        let mut s = self.header(&format!("catcher-{}-merge", self.study_name));
        s.push_str(&format!("#SBATCH --cpus-per-task=1\n#SBATCH --output={}/logs/merge.out\n", self.out_dir));
        s.push_str(&format!(
            "# Merges the {n} shard stores of study {name} into {db} and reports missing runs.\n\
             set -euo pipefail\ncd {workdir}\nCATCHER=\"${{CATCHER:-{catcher}}}\"\n\
             \"$CATCHER\" study merge --into {db} {out}/shard-*.db\n",
            n = self.array,
            name = self.study_name,
            db = quoted(&self.db),
            workdir = quoted(&self.workdir),
            catcher = self.catcher.replace('"', "\\\""),
            out = quoted(&self.out_dir),
        ));
        s
    }

    /// Submits the array, then the merge with `--dependency=afterok:<array job>`.
    pub fn submit_script(&self) -> String {
        format!(
            "#!/bin/bash\n# Submits the array job and the merge job that waits for all of it.\nset -euo pipefail\n\
             mkdir -p {out}/logs\n\
             array_job=$(sbatch --parsable {out}/array.sbatch)\n\
             array_job=${{array_job%%;*}}\n\
             sbatch --parsable --dependency=afterok:\"$array_job\" {out}/merge.sbatch\n\
             echo \"submitted array job $array_job ({n} tasks) and its merge\"\n",
            out = quoted(&self.out_dir),
            n = self.array
        )
    }

    /// Writes `array.sbatch`, `merge.sbatch` and `submit.sh` into `out_dir`.
    pub fn write(&self) -> Result<Vec<String>, StudyError> {
        self.check()?;
        let dir = Path::new(&self.out_dir);
        let io = |e: std::io::Error| StudyError::Io { path: self.out_dir.clone(), message: e.to_string() };
        std::fs::create_dir_all(dir.join("logs")).map_err(io)?;
        let mut written = Vec::new();
        for (file, text) in [("array.sbatch", self.array_script()), ("merge.sbatch", self.merge_script()), ("submit.sh", self.submit_script())] {
            let path = dir.join(file);
            std::fs::write(&path, text).map_err(io)?;
            #[cfg(unix)]
            {
                use std::os::unix::fs::PermissionsExt;
                std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).map_err(io)?;
            }
            written.push(path.display().to_string());
        }
        Ok(written)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slurm_time_limits() {
        for t in ["01:00:00", "100:00:00", "2-12:30:00"] {
            assert!(checked_time(t).is_ok(), "{t}");
        }
        for t in ["1:00", "01:60:00", "x-01:00:00", "", "01:00:00:00"] {
            assert!(checked_time(t).is_err(), "{t}");
        }
    }
}
