//! The study runner: expands a study, registers it in the store, and spreads
//! the runs still to do over a rayon pool. Workers only simulate; they send
//! their results to one writer task that commits them in batches, so a kill
//! loses at most the runs in flight and rerunning resumes.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use rayon::prelude::*;
use sha2::{Digest, Sha256};

/// Revision of the physics behind every stored number. It is part of a study's
/// identity, so a store written by a model that computed other numbers for the
/// same inputs (e.g. before issue #10's corrections) is refused on resume
/// instead of mixed with new runs. Change it with any change that moves results.
pub const PHYSICS_REVISION: &str = "2026-12-25c issue-12: the wavy spring hands its contacts' friction to the integrator as stiff terms (implicit, moves spring drops by integration error) and the coupling of terms meeting shared columns is summed through the columns covering each state; before it, 2026-12-25b issue-13: a step that starts with every friction term settled is taken on the stick manifold, each stage projected with its own friction terms (moves drops at the text's eps_f 1e4), and the coupling VᵀU summed in a new order (eps_f 100 drops move by rounding); before it, 2026-12-25 issue-13: the IMEX steps settle stuck friction slips onto their quasi-steady value (moves drops whose friction is stiff against the step, as at the text's eps_f 1e4; eps_f 100 drops checked unchanged); before it, 2026-12-24 issue-13: peak contact force and deepest penetration read between step ends from the steps' interpolants; before it, 2026-12-20d issue-13: ark436 solves each stage for the friction law itself (Newton on the slips where the arctan bends) and refreshes T when a law has bent away from it; before it, 2026-12-20c issue-13: the shaft friction term of T carries the slip's position gradient (t turning with the contact, F_N μ'(s) δ̇/e); before it, 2026-12-20b issue-13: ark436 with its error estimate filtered through W⁻¹ and the shaft friction in T by its slip alone; before it, 2026-12-20 issue-13: the balls' velocity error scale d·ω_ball (was d·1e3 s⁻¹); before it, 2026-12-19 issue-13: ark436 (IMEX, friction slope implicit) the default at 3e-6; before it, 2026-12-15 issue-13 round 2: ros34pw2 with the housing in T and T reused 3 steps (dopri5 at 1e-7 with PI control and interpolated onsets; issue-10's Table 1, elastic-only damping, race inertia, ±τ0)";
use tokio::sync::mpsc;

use super::error::StudyError;
use super::expand::{FIDELITY_KEY, Plan, plan};
use super::spec::{BASELINE_KEY, StudySpec};
use super::store::{Owner, RunEvent, RunOutcome, RunTask, Store};
use crate::case::{Override, build_in, parse};
use crate::sim::{DropStatus, history_table, simulate_drop};

/// Rate of the decimated history stored per run, Hz.
pub const STORED_HISTORY_RATE_HZ: f64 = 1000.0;
/// Largest number of worker events committed in one transaction.
const BATCH: usize = 32;
/// Longest a finished result waits before it is committed.
const FLUSH_AFTER: Duration = Duration::from_millis(500);

/// A study read from its file, with its base case.
#[derive(Debug, Clone)]
pub struct LoadedStudy {
    pub spec: StudySpec,
    pub spec_text: String,
    pub base_case_path: PathBuf,
    pub base_case_text: String,
    pub plan: Plan,
    /// Every file a run's case reads (O-ring data, fitted models), with the
    /// sha256 of its content: part of the study's identity ([`Self::hash`]).
    pub inputs: Vec<(PathBuf, String)>,
    /// The first run's [`crate::case::BuiltCase::notes`] (how its inputs were read).
    pub notes: Vec<String>,
    /// Per fidelity level, its own base case (path, text) if it names one.
    pub level_cases: Vec<Option<(PathBuf, String)>>,
}

/// The folder the study file's relative paths start from, given where its
/// base case (`relative` in the study file) was found.
fn study_dir(base_case_path: &Path, relative: &Path) -> PathBuf {
    let mut dir = base_case_path.parent().unwrap_or(Path::new(".")).to_path_buf();
    let up = relative.parent().map_or(0, |p| p.components().count());
    if relative.components().any(|c| matches!(c, std::path::Component::ParentDir)) {
        return dir;
    }
    for _ in 0..up {
        dir = dir.parent().unwrap_or(Path::new(".")).to_path_buf();
    }
    dir
}

impl LoadedStudy {
    /// Reads the study file and its base case, and checks that every run's case builds.
    pub fn read(path: &Path) -> Result<Self, StudyError> {
        let (spec, spec_text) = StudySpec::read(path)?;
        let base_case_path = path.parent().unwrap_or(Path::new(".")).join(&spec.study.base_case);
        let base_case_text = std::fs::read_to_string(&base_case_path).map_err(|e| StudyError::Io {
            path: base_case_path.display().to_string(),
            message: format!("{e} (study.base_case is relative to the study file)"),
        })?;
        Self::from_parts(spec, spec_text, base_case_path, base_case_text, None)
    }

    /// A study from its text and its base case's (a service's submission).
    /// `base_case_path` places the case: the files it names are read relative
    /// to its folder. With `confine`, every such file must lie under one of
    /// those folders (after resolving `..` and links), or the study is
    /// refused before any of them is read.
    pub fn from_parts(
        spec: StudySpec,
        spec_text: String,
        base_case_path: PathBuf,
        base_case_text: String,
        confine: Option<&[PathBuf]>,
    ) -> Result<Self, StudyError> {
        let plan = plan(&spec)?;
        let dir = study_dir(&base_case_path, &spec.study.base_case);
        let mut level_cases = Vec::new();
        for (i, f) in spec.fidelity.iter().enumerate() {
            let Some(rel) = &f.base_case else {
                level_cases.push(None);
                continue;
            };
            let path = dir.join(rel);
            if let Some(roots) = confine {
                within(roots, &path)?;
            }
            let text = std::fs::read_to_string(&path).map_err(|e| StudyError::Io {
                path: path.display().to_string(),
                message: format!("{e} (fidelity[{i}].base_case is relative to the study file)"),
            })?;
            level_cases.push(Some((path, text)));
        }
        let mut study = Self { spec, spec_text, base_case_path, base_case_text, plan, inputs: Vec::new(), notes: Vec::new(), level_cases };
        if let Some(roots) = confine {
            for f in study.input_files()? {
                within(roots, &f)?;
            }
        }
        study.inputs = study.read_inputs()?;
        // Fail early on a path that does not exist in the case or a value it rejects.
        if let (Some(d), Some(s)) = (study.plan.designs.first(), study.plan.samples.first()) {
            let case = study.build_case(&RunTask { id: 0, design_index: 0, sample_index: 0, design: d.clone(), sample: s.clone() })?;
            study.check_metrics_are_computed(&case)?;
            study.notes = case.notes;
            // And every choice and fidelity level (their `set` and base cases
            // make other cases): the first design of each choice at each level.
            for d in study.check_designs() {
                study.build_case(&RunTask { id: 0, design_index: 0, sample_index: 0, design: d, sample: s.clone() })?;
            }
            // And every baseline (the last designs).
            let n = study.plan.designs.len();
            for (k, d) in study.plan.designs[n - study.spec.baseline.len()..].iter().enumerate() {
                study.build_case(&RunTask { id: 0, design_index: (n - study.spec.baseline.len() + k) as i64, sample_index: 0, design: d.clone(), sample: s.clone() })?;
            }
        }
        Ok(study)
    }

    /// Refuses objectives and constraints the case's bearing models do not
    /// compute (e.g. `life_drops` on ring ABs): every run would have no value
    /// for them and the study (or the optimiser) would judge nothing.
    fn check_metrics_are_computed(&self, case: &crate::case::BuiltCase) -> Result<(), StudyError> {
        use crate::model::bearing::AuxBearing;
        use super::metrics::Metric;
        let balls: Vec<_> = case.model.bearings.iter().filter_map(|b| if let AuxBearing::Ball(x) = b { Some(x) } else { None }).collect();
        let sleeves: Vec<_> = case.model.bearings.iter().filter_map(|b| if let AuxBearing::Sleeve(x) = b { Some(x) } else { None }).collect();
        let goals = self.spec.objective.iter().enumerate().map(|(i, o)| (format!("objective[{i}].metric"), &o.metric));
        let limits = self.spec.constraint.iter().enumerate().map(|(i, c)| (format!("constraint[{i}].metric"), &c.metric));
        for (field, name) in goals.chain(limits) {
            let why = match Metric::parse(name) {
                Some(Metric::LifeDrops) if balls.is_empty() => "is computed only by ball-by-ball ABs (type = \"ball\"); the case's bearings are ring ABs",
                Some(Metric::MaxTemperatureRiseK) if !balls.iter().any(|b| b.thermal.is_some()) && !sleeves.iter().any(|s| s.heat.is_some()) => {
                    "is computed only by ball-by-ball or sleeve ABs with their thermal model on (type = \"ball\" or \"sleeve\", thermal.enabled = true)"
                }
                Some(Metric::MaxVonMisesPa) if sleeves.is_empty() => "is computed only by sleeve ABs (type = \"sleeve\")",
                Some(Metric::LifeDropsCalibrated) if !balls.iter().any(|b| b.fatigue.calibrated_coefficient_pa.is_some()) => {
                    "needs a ball-by-ball AB with fatigue.calibrated_sn_coefficient_pa set"
                }
                _ => continue,
            };
            return Err(StudyError::invalid(field, format!("'{name}' {why}")));
        }
        Ok(())
    }

    /// The first grid design of each choice, at each fidelity level (with
    /// its level's key): designs whose cases differ by more than numbers.
    fn check_designs(&self) -> Vec<super::expand::Assignment> {
        use super::expand::{Assignment, Value};
        let mut firsts: Vec<Assignment> = Vec::new();
        let choice = |a: &Assignment| self.spec.categorical().and_then(|(_, c)| a.choice(&c.path).map(str::to_string));
        for d in &self.plan.designs {
            if !firsts.iter().any(|f| choice(f) == choice(d)) {
                firsts.push(d.clone());
            }
        }
        if self.spec.fidelity.is_empty() {
            return firsts;
        }
        firsts
            .iter()
            .flat_map(|d| {
                self.spec.fidelity.iter().map(move |f| {
                    let mut a = d.clone();
                    a.0.push((FIDELITY_KEY.to_string(), Value::Choice(f.name.clone())));
                    a
                })
            })
            .collect()
    }

    /// The base case (path, text) of a design: its fidelity level's own, else the study's.
    fn base_case_of(&self, design: &super::expand::Assignment) -> (&Path, &str) {
        let own = design.fidelity().and_then(|name| {
            let i = self.spec.fidelity.iter().position(|f| f.name == name)?;
            self.level_cases.get(i)?.as_ref()
        });
        match own {
            Some((p, t)) => (p.as_path(), t.as_str()),
            None => (self.base_case_path.as_path(), self.base_case_text.as_str()),
        }
    }

    /// The files the runs' cases read. Design variables are numbers, so only
    /// the study's `set`, the choices' and levels' `set` and base cases, and
    /// the baselines' can change which files a case names: the first design
    /// of every choice at every level, and every baseline, cover all of them.
    pub fn input_files(&self) -> Result<Vec<PathBuf>, StudyError> {
        let (Some(_), Some(s)) = (self.plan.designs.first(), self.plan.samples.first()) else { return Ok(Vec::new()) };
        let n = self.plan.designs.len();
        let mut tasks = self.check_designs();
        tasks.extend(self.plan.designs[n - self.spec.baseline.len().min(n)..].iter().cloned());
        let mut files = Vec::new();
        for design in tasks {
            let (path, text) = self.base_case_of(&design);
            let dir = path.parent().unwrap_or(Path::new("."));
            let task = RunTask { id: 0, design_index: 0, sample_index: 0, design, sample: s.clone() };
            let spec = parse(text, &self.overrides(&task)?, &path.display().to_string())?;
            files.extend(spec.input_files().into_iter().map(|f| dir.join(f)));
        }
        files.sort();
        files.dedup();
        Ok(files)
    }

    /// [`Self::input_files`] with the sha256 of each one's content.
    fn read_inputs(&self) -> Result<Vec<(PathBuf, String)>, StudyError> {
        self.input_files()?
            .into_iter()
            .map(|f| {
                let bytes = std::fs::read(&f).map_err(|e| StudyError::Io { path: f.display().to_string(), message: format!("{e} (a file the study's case reads)") })?;
                let digest: String = Sha256::digest(&bytes).iter().map(|b| format!("{b:02x}")).collect();
                Ok((f, digest))
            })
            .collect()
    }

    /// sha256 of the study text, the base case text, the content of every
    /// file the cases read and catcher's [`PHYSICS_REVISION`]: results of
    /// another model revision or of other input data never mix in.
    pub fn hash(&self) -> String {
        let mut h = Sha256::new();
        h.update(PHYSICS_REVISION.as_bytes());
        h.update([0]);
        h.update(self.spec_text.as_bytes());
        h.update([0]);
        h.update(self.base_case_text.as_bytes());
        for (_, text) in self.level_cases.iter().flatten() {
            h.update([0]);
            h.update(text.as_bytes());
        }
        for (path, digest) in &self.inputs {
            let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            h.update([0]);
            h.update(name.as_bytes());
            h.update([0]);
            h.update(digest.as_bytes());
        }
        h.finalize().iter().map(|b| format!("{b:02x}")).collect()
    }

    /// The overrides that turn the base case into one run's case.
    pub fn overrides(&self, task: &RunTask) -> Result<Vec<Override>, StudyError> {
        let mut o: Vec<Override> = self.spec.study.set.iter().map(|s| s.parse()).collect::<Result<_, _>>()?;
        if let Some(d) = self.spec.study.duration_s {
            o.push(Override::new("drop.duration_s", toml::Value::Float(d)));
        }
        // A baseline's design values only place it in tables and maps; its `set` makes the case.
        let baseline = task.design.get(BASELINE_KEY).map_or(0, |k| k as usize);
        if baseline > 0 {
            let b = self.spec.baseline.get(baseline - 1).ok_or_else(|| StudyError::Query(format!("design has unknown baseline {baseline}")))?;
            for s in &b.set {
                o.push(s.parse()?);
            }
        } else {
            // The fidelity level's overrides, then the choice's own `set`, then the values.
            if let Some(name) = task.design.fidelity() {
                let f = self.spec.fidelity.iter().find(|f| f.name == name).ok_or_else(|| StudyError::Query(format!("design has unknown fidelity '{name}'")))?;
                for s in &f.set {
                    o.push(s.parse()?);
                }
            }
            if let Some((_, c)) = self.spec.categorical() {
                if let Some(choice) = task.design.choice(&c.path) {
                    for s in c.set.get(choice).into_iter().flatten() {
                        o.push(s.parse()?);
                    }
                }
            }
            for (path, v) in task.design.0.iter().filter(|(p, _)| p != BASELINE_KEY && p != FIDELITY_KEY) {
                o.push(Override::new(path, v.to_toml()));
            }
        }
        for (path, v) in &task.sample.0 {
            o.push(Override::new(path, v.to_toml()));
        }
        Ok(o)
    }

    pub fn build_case(&self, task: &RunTask) -> Result<crate::case::BuiltCase, StudyError> {
        let (path, text) = self.base_case_of(&task.design);
        let spec = parse(text, &self.overrides(task)?, &path.display().to_string())?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Ok(build_in(&spec, &self.spec.study.name, dir)?)
    }

    /// Simulates one run. Never panics the study: errors become failed runs.
    pub fn simulate(&self, task: &RunTask) -> RunOutcome {
        let started = Instant::now();
        let case = match self.build_case(task) {
            Ok(c) => c,
            Err(e) => {
                return RunOutcome { summary: None, error: Some(e.to_string()), history_csv: None, wall_time_s: 0.0 };
            }
        };
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            simulate_drop(&case.name, case.model.clone(), &case.settings, &mut |_| {})
        }));
        let wall_time_s = started.elapsed().as_secs_f64();
        match result {
            Ok(r) => {
                let stride = (case.settings.sample_rate_hz / STORED_HISTORY_RATE_HZ).round().max(1.0) as usize;
                let error = match r.summary.status {
                    DropStatus::Completed => None,
                    DropStatus::Diverged => Some(r.summary.error.clone().unwrap_or_else(|| "diverged".into())),
                };
                RunOutcome {
                    history_csv: Some((case.settings.sample_rate_hz / stride as f64, history_table(&case.model, &r.history, stride))),
                    summary: Some(r.summary),
                    error,
                    wall_time_s,
                }
            }
            Err(_) => RunOutcome { summary: None, error: Some("the simulation panicked (a bug: please report it)".into()), history_csv: None, wall_time_s },
        }
    }
}

/// Refuses a file outside every one of `roots` (a case that names
/// `../../etc/passwd` or an absolute path on a server): roots and file are
/// compared after resolving `..` and symbolic links. A file that does not
/// exist is judged by its path's own components, and left to its reader.
pub fn within(roots: &[PathBuf], file: &Path) -> Result<(), StudyError> {
    let outside = || {
        let dirs: Vec<String> = roots.iter().map(|r| r.display().to_string()).collect();
        StudyError::invalid(
            "case input file",
            format!("'{}' is outside the data directories ({}): a case may only read files under them", file.display(), dirs.join(", ")),
        )
    };
    let roots: Vec<PathBuf> = roots.iter().filter_map(|r| r.canonicalize().ok()).collect();
    match file.canonicalize() {
        Ok(f) if roots.iter().any(|r| f.starts_with(r)) => Ok(()),
        Ok(_) => Err(outside()),
        Err(_) if file.is_absolute() || file.components().any(|c| matches!(c, std::path::Component::ParentDir)) => Err(outside()),
        Err(_) => Ok(()),
    }
}

/// A request to stop a study or an optimisation: workers start no new run,
/// runs in flight finish and are stored, claimed runs not started are given
/// back, and the runner returns [`StudyError::Cancelled`].
#[derive(Debug, Clone, Default)]
pub struct Cancel(std::sync::Arc<std::sync::atomic::AtomicBool>);

impl Cancel {
    pub fn cancel(&self) {
        self.0.store(true, std::sync::atomic::Ordering::SeqCst);
    }
    pub fn is_cancelled(&self) -> bool {
        self.0.load(std::sync::atomic::Ordering::SeqCst)
    }
}

/// One of `count` disjoint slices of a study's runs (`catcher study shard`):
/// the runs whose position in the run list, design_index × samples +
/// sample_index, is `index` modulo `count`. Round-robin over the list puts
/// the runs of each design (alike in cost) into different slices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Slice {
    pub index: usize,
    pub count: usize,
}

impl Slice {
    pub fn new(index: usize, count: usize) -> Result<Self, StudyError> {
        if count == 0 || index >= count {
            return Err(StudyError::Query(format!("--index {index} --of {count}: need --of ≥ 1 and 0 ≤ --index < --of")));
        }
        Ok(Self { index, count })
    }

    pub fn holds(&self, design_index: i64, sample_index: i64, samples: usize) -> bool {
        ((design_index as usize) * samples + sample_index as usize) % self.count == self.index
    }
}

/// How to run a study.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    pub db: PathBuf,
    /// Worker threads (0: all cores).
    pub jobs: usize,
    pub retry_failed: bool,
    pub cancel: Cancel,
    /// Run only this slice of the runs (a shard store).
    pub slice: Option<Slice>,
    /// Take the study's registration (design points and runs) from this
    /// store first: how a shard gets an optimiser's proposed batch.
    pub from: Option<PathBuf>,
}

/// What a study run did.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RunReport {
    pub study: String,
    pub total_runs: usize,
    pub already_done: usize,
    pub simulated: usize,
    pub failed: usize,
    pub wall_time_s: f64,
    pub complete: bool,
    /// Runs another live process was simulating when this one ran out of work.
    pub held_elsewhere: i64,
    /// One of those processes (`host:pid:start`).
    pub other_owner: Option<String>,
}

/// Progress callback: (runs finished in this process, runs to do in this process).
pub type Progress<'a> = &'a (dyn Fn(usize, usize) + Sync);

/// Runs (or resumes) a study.
pub fn run_study(study: &LoadedStudy, options: &RunOptions, progress: Progress) -> Result<RunReport, StudyError> {
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(|e| StudyError::Database { path: options.db.display().to_string(), message: e.to_string() })?;
    runtime.block_on(run_async(study, options, progress))
}

async fn run_async(study: &LoadedStudy, options: &RunOptions, progress: Progress<'_>) -> Result<RunReport, StudyError> {
    let started = Instant::now();
    let name = &study.spec.study.name;
    if study.spec.optimizer.is_some() && options.from.is_none() {
        return Err(StudyError::invalid(
            "optimizer",
            format!(
                "study '{name}' has an [optimizer] section: run it with `catcher study optimize` \
                 (or shard its proposed batch with `catcher study shard … --from STORE`)"
            ),
        ));
    }
    let store = Store::open(&options.db).await?;
    let id = match &options.from {
        Some(from) => {
            super::merge::merge_study(&store, from, name).await?;
            store.study(name).await?.id
        }
        None => store.register(name, &study.spec_text, &study.hash(), &study.base_case_text, &study.plan).await?,
    };
    let samples = study.plan.samples.len();
    if let Some(s) = options.slice {
        store.set_shard(id, s, samples).await?;
    }
    if options.retry_failed {
        store.reset_failed(id).await?;
    }
    let in_slice = |d: i64, s: i64| options.slice.is_none_or(|slice| slice.holds(d, s, samples));
    let total = store.runs(id).await?.iter().filter(|r| in_slice(r.design_index, r.sample_index)).count();
    let todo = store.pending(id, false).await?.iter().filter(|t| in_slice(t.design_index, t.sample_index)).count();
    // Claim a few runs per worker at a time, so processes on one study (on
    // one machine or a shared disk) split the work; renew their leases while
    // simulating (execute's writer); a dead process's runs are reclaimed.
    let owner = Owner::this_process();
    let workers = if options.jobs == 0 { rayon::current_num_threads() } else { options.jobs };
    let (mut finished, mut failed) = (0, 0);
    progress(0, todo);
    loop {
        if options.cancel.is_cancelled() {
            store.release(id, &owner).await?;
            return Err(StudyError::Cancelled(name.clone()));
        }
        let tasks = store.claim(id, &owner, false, 2 * workers, LEASE_S, options.slice.map(|s| (s, samples))).await?;
        if tasks.is_empty() {
            break;
        }
        let offset = finished;
        let progress = |done: usize, _: usize| progress((offset + done).min(todo), todo);
        let (f, e) = execute(&store, study, tasks, options.jobs, &progress, Some(&owner), &options.cancel).await?;
        finished += f;
        failed += e;
    }
    let complete = match options.slice {
        None => store.finish_if_complete(id).await?,
        Some(_) => store.pending(id, false).await?.iter().all(|t| !in_slice(t.design_index, t.sample_index)),
    };
    let (held_elsewhere, other_owner) = store.held_elsewhere(id, &owner).await?;
    Ok(RunReport {
        study: name.clone(),
        total_runs: total,
        already_done: total - todo,
        simulated: finished,
        failed,
        wall_time_s: started.elapsed().as_secs_f64(),
        complete,
        held_elsewhere,
        other_owner,
    })
}

/// How long a claimed run stays claimed without a renewal, s. The writer
/// renews every quarter of it while its process simulates.
pub const LEASE_S: f64 = 60.0;

/// Simulates `tasks` on `jobs` rayon workers (0: all cores) while one writer
/// commits their results in batches. Returns (runs finished, runs failed).
pub(crate) async fn execute(
    store: &Store,
    study: &LoadedStudy,
    tasks: Vec<RunTask>,
    jobs: usize,
    progress: Progress<'_>,
    owner: Option<&Owner>,
    cancel: &Cancel,
) -> Result<(usize, usize), StudyError> {
    let todo = tasks.len();
    progress(0, todo);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| StudyError::Query(format!("cannot start {jobs} worker threads: {e}")))?;
    let (tx, mut rx) = mpsc::unbounded_channel::<RunEvent>();
    // Set when the writer fails: workers start no new run, and the writer
    // joins them before it returns the error.
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let worker = {
        let study = study.clone();
        let stop = stop.clone();
        let cancel = cancel.clone();
        std::thread::spawn(move || {
            pool.install(|| {
                tasks.par_iter().for_each_with(tx, |tx, task| {
                    if stop.load(std::sync::atomic::Ordering::Relaxed) || cancel.is_cancelled() {
                        return;
                    }
                    let _ = tx.send(RunEvent::Started { id: task.id });
                    let outcome = study.simulate(task);
                    let _ = tx.send(RunEvent::Finished { id: task.id, outcome });
                });
            });
        })
    };
    let join = |worker: std::thread::JoinHandle<()>| worker.join().map_err(|_| StudyError::Query("a worker thread panicked".into()));

    // The one writer: batch events, commit on size or age.
    let (mut finished, mut failed) = (0usize, 0usize);
    let mut batch: Vec<RunEvent> = Vec::new();
    let mut oldest: Option<Instant> = None;
    let mut renewed = Instant::now();
    loop {
        if let Some(o) = owner {
            if renewed.elapsed().as_secs_f64() > LEASE_S / 4.0 {
                if let Err(e) = store.renew(o, LEASE_S).await {
                    stop.store(true, std::sync::atomic::Ordering::Relaxed);
                    drop(rx);
                    join(worker)?;
                    return Err(e);
                }
                renewed = Instant::now();
            }
        }
        let wait = oldest.map_or(FLUSH_AFTER, |t| FLUSH_AFTER.saturating_sub(t.elapsed()));
        let event = tokio::time::timeout(wait, rx.recv()).await;
        let closed = matches!(event, Ok(None));
        if let Ok(Some(e)) = event {
            if let RunEvent::Finished { outcome, .. } = &e {
                finished += 1;
                failed += usize::from(outcome.error.is_some());
                progress(finished, todo);
            }
            oldest.get_or_insert_with(Instant::now);
            batch.push(e);
        }
        let due = oldest.is_some_and(|t| t.elapsed() >= FLUSH_AFTER);
        if !batch.is_empty() && (batch.len() >= BATCH || due || closed) {
            if let Err(e) = store.write(&batch).await {
                stop.store(true, std::sync::atomic::Ordering::Relaxed);
                drop(rx);
                join(worker)?;
                return Err(e);
            }
            batch.clear();
            oldest = None;
        }
        if closed {
            break;
        }
    }
    join(worker)?;
    Ok((finished, failed))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_study_identity_includes_the_physics_revision() {
        // A store written before the revision was part of the identity holds
        // sha256(spec ∖0 base case); today's identity must differ from it, so
        // such a store is refused on resume instead of mixed with new runs.
        let study = LoadedStudy::read(Path::new("studies/support-friction.toml")).unwrap();
        let mut old = Sha256::new();
        old.update(study.spec_text.as_bytes());
        old.update([0]);
        old.update(study.base_case_text.as_bytes());
        let old: String = old.finalize().iter().map(|b| format!("{b:02x}")).collect();
        assert_ne!(study.hash(), old);
        assert_eq!(study.hash(), study.hash());
    }
}
