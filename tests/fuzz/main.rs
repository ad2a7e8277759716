//! Fuzzing of every reader of user input (#14 item 10): the case parser and
//! builder, the study parser and expansion, the O-ring CSV reader (and the
//! fit it feeds), the stress-history reader (and the rainflow count it feeds).
//!
//! Each target takes structured mutations of the shipped files
//! ([`mutate`]). No input may panic or hang: each is accepted, or refused with
//! a bad-input error (exit status 2 in the CLI) that names a mutated field.
//! A fixed seed makes a run reproducible; `CATCHER_FUZZ_INPUTS` and
//! `CATCHER_FUZZ_SEED` make it longer or different (docs/fuzzing.md).
//! Failing inputs are written to `target/fuzz-failures/<target>/`; those that
//! found bugs live on in `tests/fuzz_corpus/<target>/`, run by
//! [`regression_corpus_is_accepted_or_refused_cleanly`].

mod mutate;

use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use mutate::Mutant;

/// Longest one input may take before it counts as a hang.
const SLOW: Duration = Duration::from_secs(10);
/// Inputs per target in `cargo test`.
const DEFAULT_INPUTS: usize = 10_000;

/// How a target judged an input.
enum Verdict {
    Accepted,
    /// Refused; `bad_input` is whether the CLI would exit with status 2.
    Refused { message: String, bad_input: bool },
}

struct Target {
    name: &'static str,
    /// Shipped files the mutations start from: (origin, text).
    bases: Vec<(String, String)>,
    mutate: fn(&mut ChaCha8Rng, &str) -> Mutant,
    run: fn(&str, &str) -> Verdict,
}

fn read_bases(dir: &str, ext: &str) -> Vec<(String, String)> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    files.sort();
    files.into_iter().map(|p| (p.display().to_string(), std::fs::read_to_string(&p).unwrap())).collect()
}

fn refused(message: String, bad_input: bool) -> Verdict {
    Verdict::Refused { message, bad_input }
}

fn case_target() -> Target {
    Target {
        name: "case",
        bases: read_bases("studies/cases", "toml"),
        mutate: mutate::toml_mutant,
        run: |text, origin| {
            let spec = match catcher::case::parse(text, &[], origin) {
                Ok(s) => s,
                Err(e) => return refused(e.to_string(), true),
            };
            let case = match catcher::case::build_in(&spec, "fuzz", Path::new("studies/cases")) {
                Ok(c) => c,
                Err(e) => return refused(e.to_string(), true),
            };
            // What `catcher simulate` does before the first step: assemble
            // the drop (modal reduction) and evaluate the right-hand side.
            use catcher::sim::{DropSystem, OdeSystem};
            let system = DropSystem::new(case.model, case.settings.modal_cutoff_hz);
            let y0 = system.initial_state();
            let mut dy = vec![0.0; y0.len()];
            system.rhs(0.0, &y0, &mut dy);
            if let Some(i) = dy.iter().position(|v| !v.is_finite()) {
                return refused(format!("an accepted case has a non-finite initial derivative (state {i} of {})", dy.len()), false);
            }
            Verdict::Accepted
        },
    }
}

fn study_target() -> Target {
    Target {
        name: "study",
        bases: read_bases("studies", "toml"),
        mutate: mutate::toml_mutant,
        run: |text, origin| {
            use catcher::study::spec::StudySpec;
            let spec = match StudySpec::parse(text, origin) {
                Ok(s) => s,
                Err(e) => return refused(e.to_string(), e.is_bad_input()),
            };
            let checked = spec.goals().and_then(|_| spec.limits()).and_then(|_| catcher::study::expand::plan(&spec));
            match checked {
                Ok(_) => Verdict::Accepted,
                Err(e) => refused(e.to_string(), e.is_bad_input()),
            }
        },
    }
}

fn oring_target() -> Target {
    Target {
        name: "oring_csv",
        bases: read_bases("data/oring", "csv"),
        mutate: mutate::csv_mutant,
        run: |text, origin| {
            let data = match catcher::fit::OringData::parse(text, origin) {
                Ok(d) => d,
                Err(e) => return refused(e, true),
            };
            match catcher::fit::fit_relaxation(&data, &catcher::fit::pole_grid(&data, 3)) {
                Ok(m) => {
                    let r = m.report(&data);
                    if r.max_relative_error.is_nan() {
                        return refused(format!("accepted data gave a NaN fit error: {r:?}"), false);
                    }
                    Verdict::Accepted
                }
                Err(e) => refused(e.to_string(), false),
            }
        },
    }
}

fn rainflow_target() -> Target {
    // A stress history as `catcher rainflow` reads it: a header and `t,value` rows.
    let history: String = std::iter::once("t_s,stress_pa".to_string())
        .chain((0..120).map(|i| {
            let t = i as f64 * 1e-4;
            format!("{t},{:.6e}", 1.2e9 * (1.0 + (t * 2500.0).sin() * (t * 400.0).cos()))
        }))
        .collect::<Vec<_>>()
        .join("\n");
    Target {
        name: "rainflow",
        bases: vec![("history.csv".into(), history)],
        mutate: mutate::csv_mutant,
        run: |text, origin| {
            use catcher::life::{ShearSnCurve, miner_damage, parse_series, rainflow};
            let values = match parse_series(text, origin) {
                Ok(v) => v,
                Err(e) => return refused(e, true),
            };
            let cycles = rainflow(&values);
            let d = miner_damage(&cycles, &ShearSnCurve::bearing_steel());
            if d.damage.is_nan() || d.damage < 0.0 {
                return refused(format!("accepted history gave Miner damage {}", d.damage), false);
            }
            Verdict::Accepted
        },
    }
}

thread_local! {
    /// The message of a panic inside a target, caught by the hook.
    static PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
    static IN_TARGET: RefCell<bool> = const { RefCell::new(false) };
}

/// Panics inside targets are recorded, not printed; any other panic (a
/// failing assertion) is reported as usual.
fn install_panic_hook() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if IN_TARGET.with(|t| *t.borrow()) {
                let at = info.location().map(|l| format!(" at {}:{}", l.file(), l.line())).unwrap_or_default();
                let msg = info
                    .payload()
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| info.payload().downcast_ref::<String>().cloned())
                    .unwrap_or_default();
                PANIC.with(|p| *p.borrow_mut() = Some(format!("{msg}{at}")));
            } else {
                default(info);
            }
        }));
    });
}

/// Inputs being judged, for the watchdog: (target, description, text, start).
static IN_FLIGHT: Mutex<Vec<(u64, String, String, Instant)>> = Mutex::new(Vec::new());

/// Aborts the test process (printing the input) if one input runs for more
/// than 3 × [`SLOW`]: a hang would otherwise stall the suite silently.
fn start_watchdog() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        std::thread::spawn(|| {
            loop {
                std::thread::sleep(Duration::from_millis(500));
                let hung = IN_FLIGHT.lock().unwrap().iter().find(|(.., t)| t.elapsed() > 3 * SLOW).cloned();
                if let Some((_, desc, text, _)) = hung {
                    use std::io::Write;
                    let dir = Path::new("target/fuzz-failures");
                    let _ = std::fs::create_dir_all(dir);
                    let _ = std::fs::write(dir.join("hang.txt"), &text);
                    let _ = writeln!(std::io::stderr(), "fuzz: an input hangs ({desc}); written to target/fuzz-failures/hang.txt");
                    std::process::abort();
                }
            }
        });
    });
}

/// One failure: what was wrong, and the input.
struct Finding {
    what: String,
    mutant: Mutant,
}

/// Judges one input; `None` if it is handled cleanly. Counts acceptances in `accepted`.
fn judge(target: &Target, origin: &str, m: &Mutant, accepted: &std::sync::atomic::AtomicUsize) -> Option<String> {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let id = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    IN_FLIGHT.lock().unwrap().push((id, m.description.clone(), m.text.clone(), Instant::now()));
    let started = Instant::now();
    IN_TARGET.with(|t| *t.borrow_mut() = true);
    let verdict = std::panic::catch_unwind(|| (target.run)(&m.text, origin));
    IN_TARGET.with(|t| *t.borrow_mut() = false);
    let elapsed = started.elapsed();
    IN_FLIGHT.lock().unwrap().retain(|(i, ..)| *i != id);
    let problem = match verdict {
        Err(_) => Some(format!("panicked: {}", PANIC.with(|p| p.borrow_mut().take()).unwrap_or_default())),
        Ok(Verdict::Accepted) => {
            accepted.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            None
        }
        Ok(Verdict::Refused { message, bad_input }) => {
            if !bad_input {
                Some(format!("refused as a runtime failure (exit 1), not as bad input: {message}"))
            } else if !m.names.is_empty() && !m.names.iter().any(|n| message.contains(n.as_str())) {
                Some(format!("the message names none of {:?}: {message}", m.names))
            } else {
                None
            }
        }
    };
    problem.or_else(|| (elapsed > SLOW).then(|| format!("took {:.1} s", elapsed.as_secs_f64())))
}

fn env_or(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// Runs `inputs` mutants of the target's files, in parallel, each seeded from
/// (seed, index) so the run does not depend on scheduling.
fn fuzz(target: Target) {
    install_panic_hook();
    start_watchdog();
    let inputs = env_or("CATCHER_FUZZ_INPUTS", DEFAULT_INPUTS as u64) as usize;
    let seed = env_or("CATCHER_FUZZ_SEED", 1);
    let started = Instant::now();
    let accepted = std::sync::atomic::AtomicUsize::new(0);
    let findings: Vec<Finding> = (0..inputs)
        .into_par_iter()
        .filter_map(|i| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ i as u64);
            let (origin, base) = &target.bases[i % target.bases.len()];
            let m = (target.mutate)(&mut rng, base);
            let m = Mutant { description: format!("{origin}: {}", m.description), ..m };
            judge(&target, origin, &m, &accepted).map(|what| Finding { what, mutant: m })
        })
        .collect();
    let accepted = accepted.into_inner();
    eprintln!(
        "fuzz {}: {inputs} inputs in {:.1} s, {accepted} accepted, {} findings",
        target.name,
        started.elapsed().as_secs_f64(),
        findings.len()
    );
    // Both outcomes must occur, or the mutations do not exercise the target.
    assert!(accepted > inputs / 50 && accepted < inputs - inputs / 50, "{accepted} of {inputs} accepted: the mutations miss the target");
    if findings.is_empty() {
        return;
    }
    let dir = PathBuf::from("target/fuzz-failures").join(target.name);
    std::fs::create_dir_all(&dir).unwrap();
    let mut report = String::new();
    let mut index = String::new();
    for (k, f) in findings.iter().enumerate() {
        std::fs::write(dir.join(format!("{k:04}.txt")), &f.mutant.text).unwrap();
        index.push_str(&format!("[{k:04}] {}\n    {}\n", f.mutant.description, f.what.replace('\n', "\n    ")));
        if k < 12 {
            report.push_str(&format!("\n  [{k:04}] {} — {}", f.mutant.description, f.what));
        }
    }
    std::fs::write(dir.join("index.txt"), index).unwrap();
    panic!("{} of {inputs} {} inputs were not handled cleanly (all in {}):{report}", findings.len(), target.name, dir.display());
}

#[test]
fn case_inputs_never_panic_and_errors_name_the_field() {
    fuzz(case_target());
}

#[test]
fn study_inputs_never_panic_and_errors_name_the_field() {
    fuzz(study_target());
}

#[test]
fn oring_csv_inputs_never_panic() {
    fuzz(oring_target());
}

#[test]
fn rainflow_inputs_never_panic() {
    fuzz(rainflow_target());
}

/// The inputs that found bugs: each handled cleanly in-process, and through
/// the CLI with exit status 0 or 2 (never 101).
#[test]
fn regression_corpus_is_accepted_or_refused_cleanly() {
    install_panic_hook();
    let targets = [case_target(), study_target(), oring_target(), rainflow_target()];
    let mut failures = Vec::new();
    let mut count = 0;
    for t in &targets {
        let dir = Path::new("tests/fuzz_corpus").join(t.name);
        let Ok(entries) = std::fs::read_dir(&dir) else { continue };
        let mut files: Vec<PathBuf> = entries.map(|e| e.unwrap().path()).collect();
        files.sort();
        for f in files {
            let text = std::fs::read_to_string(&f).unwrap();
            // The first line of a corpus file says which field the error must name: `# names: a, b`.
            let names = text.lines().next().and_then(|l| l.strip_prefix("# names:")).map_or(vec![], |n| {
                n.split(',').map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect()
            });
            let m = Mutant { text: text.clone(), description: f.display().to_string(), names };
            count += 1;
            if let Some(what) = judge(t, &f.display().to_string(), &m, &std::sync::atomic::AtomicUsize::new(0)) {
                failures.push(format!("{}: {what}", f.display()));
            }
        }
    }
    assert!(count >= 10, "the corpus has {count} files");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The same corpus through the command line: exit status 0 or 2, never 101
/// (a panic) or 1 (a runtime failure) for an input.
#[test]
fn regression_corpus_through_the_cli_exits_0_or_2() {
    let out_dir = tempfile::tempdir().unwrap();
    let mut failures = Vec::new();
    for (target, args) in [
        ("case", vec!["modes"]),
        ("study", vec!["study", "run", "--quiet", "--db"]),
        ("oring_csv", vec!["fit-oring", "--out"]),
        ("rainflow", vec!["rainflow"]),
    ] {
        let mut files: Vec<PathBuf> = std::fs::read_dir(Path::new("tests/fuzz_corpus").join(target)).unwrap().map(|e| e.unwrap().path()).collect();
        files.sort();
        for f in files {
            let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_catcher"));
            match target {
                "study" => cmd.args(&args).arg(out_dir.path().join("corpus.db")).arg(&f),
                "oring_csv" => cmd.args(&args).arg(out_dir.path()).arg(&f),
                _ => cmd.args(&args).arg(&f),
            };
            let out = cmd.output().unwrap();
            if !matches!(out.status.code(), Some(0 | 2)) {
                failures.push(format!("{}: exit {:?}: {}", f.display(), out.status.code(), String::from_utf8_lossy(&out.stderr)));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
