//! `catcher serve` end to end: the real binary on an ephemeral localhost port,
//! driven over HTTP as a script or the page would drive it.

mod common;

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

struct Server {
    child: Child,
    base: String,
}

impl Server {
    fn start(db: &Path, extra: &[&str]) -> Server {
        Self::try_start(db, extra).unwrap_or_else(|e| panic!("the server did not start: {e}"))
    }

    fn try_start(db: &Path, extra: &[&str]) -> Result<Server, String> {
        let mut args = vec!["serve", "--db", db.to_str().unwrap(), "--studies", "studies"];
        for (flag, default) in [("--bind", "127.0.0.1:0"), ("--jobs", "2")] {
            if !extra.contains(&flag) {
                args.extend([flag, default]);
            }
        }
        args.extend(extra);
        let mut child = Command::new(env!("CARGO_BIN_EXE_catcher"))
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| e.to_string())?;
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap()).read_line(&mut line).map_err(|e| e.to_string())?;
        match line.trim().strip_prefix("listening on ") {
            Some(base) => Ok(Server { child, base: base.to_string() }),
            None => {
                let status = child.wait().map_err(|e| e.to_string())?;
                let mut err = String::new();
                child.stderr.take().unwrap().read_to_string(&mut err).map_err(|e| e.to_string())?;
                Err(format!("exit {:?}: {err}", status.code()))
            }
        }
    }

    fn url(&self, path: &str) -> String {
        format!("{}{path}", self.base)
    }

    fn kill(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.kill();
    }
}

fn agent() -> ureq::Agent {
    ureq::AgentBuilder::new().timeout(Duration::from_secs(120)).build()
}

/// (status, body) of any answer, errors included.
fn answer(r: Result<ureq::Response, ureq::Error>) -> (u16, String) {
    match r {
        Ok(r) => (r.status(), r.into_string().unwrap()),
        Err(ureq::Error::Status(code, r)) => (code, r.into_string().unwrap()),
        Err(e) => panic!("request failed: {e}"),
    }
}

fn get(s: &Server, path: &str) -> (u16, String) {
    answer(agent().get(&s.url(path)).call())
}

fn get_json(s: &Server, path: &str) -> Value {
    let (code, body) = get(s, path);
    assert_eq!(code, 200, "GET {path}: {body}");
    serde_json::from_str(&body).unwrap()
}

fn post(s: &Server, path: &str, body: &str) -> (u16, String) {
    answer(agent().post(&s.url(path)).set("Content-Type", "application/toml").send_string(body))
}

/// Follows the study's server-sent events until it is done, failed or
/// cancelled; returns that last summary.
fn wait_finished(s: &Server, name: &str) -> Value {
    let r = agent().get(&s.url(&format!("/studies/{name}/events"))).call().unwrap();
    assert_eq!(r.header("content-type"), Some("text/event-stream"));
    let started = Instant::now();
    for line in BufReader::new(r.into_reader()).lines() {
        let line = line.unwrap();
        if let Some(data) = line.strip_prefix("data:") {
            let v: Value = serde_json::from_str(data.trim()).unwrap();
            if ["done", "failed", "cancelled"].contains(&v["status"].as_str().unwrap()) {
                return v;
            }
        }
        assert!(started.elapsed() < Duration::from_secs(300), "study {name} did not finish");
    }
    panic!("the event stream of {name} ended before the study finished");
}

/// `studies/support-friction.toml`, shortened: 2 × 2 designs × 2 frictions, 0.05 s drops.
fn short_support_friction(name: &str) -> String {
    common::short_support_friction(name, "0.05")
}

fn catcher(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_catcher")).args(args).output().unwrap();
    assert!(out.status.success(), "catcher {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn a_submitted_study_runs_and_answers_as_the_cli_does() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("serve.db");
    let s = Server::start(&db, &[]);
    assert_eq!(get(&s, "/healthz"), (200, "ok\n".into()));

    let (code, body) = post(&s, "/studies", &short_support_friction("sf-api"));
    assert_eq!(code, 202, "{body}");
    let queued: Value = serde_json::from_str(&body).unwrap();
    assert!(["queued", "running"].contains(&queued["status"].as_str().unwrap()), "{queued}");
    // Submitting it again while it is active is a conflict, not a second job.
    assert_eq!(post(&s, "/studies", &short_support_friction("sf-api")).0, 409);

    let last = wait_finished(&s, "sf-api");
    assert_eq!(last["status"], "done", "{last}");
    assert_eq!(last["progress"]["done"], 8, "{last}");
    assert_eq!(last["progress"]["total"], 8, "{last}");

    let detail = get_json(&s, "/studies/sf-api");
    assert_eq!(detail["status"], "done");
    assert_eq!(detail["parameters"][0], "bearing.support.stiffness_n_per_m");
    assert!(detail["spec_toml"].as_str().unwrap().contains("duration_s = 0.05"));
    let list = get_json(&s, "/studies");
    assert!(list.as_array().unwrap().iter().any(|x| x["name"] == "sf-api"));

    // The same JSON as the CLI on the same store.
    let dbs = db.to_str().unwrap();
    let cli: Value = serde_json::from_str(&catcher(&["pareto", "sf-api", "--db", dbs, "--json"])).unwrap();
    assert_eq!(get_json(&s, "/studies/sf-api/pareto"), cli);
    let cli_all: Value = serde_json::from_str(&catcher(&["pareto", "sf-api", "--db", dbs, "--json", "--all", "--x", "max_deflection_ratio", "--y", "peak_contact_force_n"])).unwrap();
    assert_eq!(get_json(&s, "/studies/sf-api/pareto?all=true&x=max_deflection_ratio&y=peak_contact_force_n"), cli_all);
    assert_eq!(cli_all["designs"].as_array().unwrap().len(), 4);
    let out = dir.path().join("map");
    let (x, y) = ("bearing.support.stiffness_n_per_m", "bearing.friction.mu_dynamic");
    catcher(&["map", "sf-api", "--db", dbs, "--x", x, "--y", y, "--out", out.to_str().unwrap()]);
    let cli_map: Value = serde_json::from_str(&std::fs::read_to_string(out.join("map.json")).unwrap()).unwrap();
    assert_eq!(get_json(&s, &format!("/studies/sf-api/map?x={x}&y={y}")), cli_map);
    assert_eq!(get(&s, &format!("/studies/sf-api/map.csv?x={x}&y={y}")).1, std::fs::read_to_string(out.join("map.csv")).unwrap());
    let show: Value = serde_json::from_str(&catcher(&["study", "show", "sf-api", "--db", dbs, "--json", "--top", "100"])).unwrap();
    assert_eq!(get_json(&s, "/studies/sf-api/designs"), show);

    // Plots.
    for (path, kind, magic) in [
        ("/studies/sf-api/map.svg", "image/svg+xml", &b"<svg"[..]),
        ("/studies/sf-api/map.png", "image/png", &b"\x89PNG"[..]),
        ("/studies/sf-api/pareto.svg", "image/svg+xml", &b"<svg"[..]),
        ("/studies/sf-api/pareto.png", "image/png", &b"\x89PNG"[..]),
    ] {
        let r = agent().get(&s.url(path)).call().unwrap();
        assert_eq!(r.content_type(), kind, "{path}");
        let mut bytes = Vec::new();
        r.into_reader().read_to_end(&mut bytes).unwrap();
        assert!(bytes.windows(magic.len()).take(200).any(|w| w == magic), "{path} is not {kind}");
    }
    assert_eq!(get(&s, "/studies/sf-api/map?x=nonsense&y=bearing.friction.mu_dynamic").0, 400);
    let (code, body) = get(&s, "/studies/sf-api/pareto?x=life_dropz");
    assert_eq!(code, 400);
    assert!(body.contains("x: unknown metric 'life_dropz'"), "{body}");

    // One drop: its summary and its history.
    let runs = get_json(&s, "/studies/sf-api/runs?design=0");
    assert_eq!(runs.as_array().unwrap().len(), 2);
    let id = runs[0]["id"].as_i64().unwrap();
    let summary = get_json(&s, &format!("/runs/{id}"));
    assert_eq!(summary["status"], "completed");
    assert!(summary["peak_contact_force_n"].as_f64().unwrap() > 0.0);
    let (code, csv) = get(&s, &format!("/runs/{id}/history.csv"));
    assert_eq!(code, 200);
    assert!(csv.starts_with("time_s,rotor_speed_rpm,"), "{}", &csv[..80.min(csv.len())]);
    assert!(csv.lines().count() > 40, "a 0.05 s drop at 1 kHz has about 50 rows");
    assert_eq!(get(&s, "/runs/999999").0, 404);

    // Delete: gone from the list and the store.
    assert_eq!(answer(agent().delete(&s.url("/studies/sf-api")).call()).0, 204);
    assert_eq!(get(&s, "/studies/sf-api").0, 404);
}

#[test]
fn the_history_is_recomputed_when_the_store_has_none() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("serve.db");
    let s = Server::start(&db, &[]);
    assert_eq!(post(&s, "/studies", &short_support_friction("sf-hist")).0, 202);
    assert_eq!(wait_finished(&s, "sf-hist")["status"], "done");
    let runs = get_json(&s, "/studies/sf-hist/runs?design=1");
    let id = runs[1]["id"].as_i64().unwrap();
    let stored = get(&s, &format!("/runs/{id}/history.csv")).1;
    catcher::study::store::blocking(async {
        let store = catcher::study::store::Store::open(&db).await.unwrap();
        let pool = sqlx::SqlitePool::connect(&format!("sqlite://{}", db.display())).await.unwrap();
        sqlx::query("DELETE FROM histories WHERE run_id = ?").bind(id).execute(&pool).await.unwrap();
        assert!(store.history(id).await.unwrap().is_none());
    });
    let (code, recomputed) = get(&s, &format!("/runs/{id}/history.csv"));
    assert_eq!(code, 200);
    // The same drop simulated again: the same numbers.
    assert_eq!(recomputed, stored);
}

#[test]
fn bad_submissions_are_refused_with_the_field_named() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("serve.db");
    let s = Server::start(&db, &["--max-body-bytes", "65536"]);
    let good = short_support_friction("sf-bad");

    let field_of = |(code, body): (u16, String)| -> (u16, String) {
        let v: Value = serde_json::from_str(&body).unwrap_or_else(|_| panic!("not JSON: {body}"));
        (code, format!("{} | {}", v["field"].as_str().unwrap_or(""), v["error"].as_str().unwrap_or_else(|| panic!("{code}: {body}"))))
    };
    // Bad TOML: the CLI's message, naming the field.
    let (code, msg) = field_of(post(&s, "/studies", &good.replace("metric = \"peak_contact_force_n\"", "metric = \"peak_forcez\"")));
    assert_eq!(code, 400);
    assert!(msg.contains("objective[0].metric") && msg.contains("unknown metric 'peak_forcez'"), "{msg}");
    let (code, msg) = field_of(post(&s, "/studies", &good.replace("duration_s = 0.05", "duration_s = \"long\"")));
    assert_eq!(code, 400);
    assert!(msg.contains("duration_s"), "{msg}");
    let (code, msg) = field_of(post(&s, "/studies", "this is [not toml"));
    assert_eq!(code, 400, "{msg}");
    // The same study as JSON fields is accepted, and as bad JSON refused.
    let (code, msg) = field_of(answer(agent().post(&s.url("/studies")).set("Content-Type", "application/json").send_string("{\"study\": ")));
    assert_eq!(code, 400, "{msg}");

    // Path traversal through the case name, the case path or a case's data file.
    for base in ["../../etc/passwd", "/etc/passwd", "cases/../../Cargo.toml", "cases/../../../../etc/hostname"] {
        let (code, msg) = field_of(post(&s, "/studies", &good.replace("cases/ring-soft-mu035.toml", base)));
        assert_eq!(code, 400, "{base}: {msg}");
        assert!(msg.starts_with("study.base_case |"), "{base}: {msg}");
    }
    let (code, msg) = field_of(post(&s, "/studies", &good.replace("cases/ring-soft-mu035.toml", "no-such-case")));
    assert_eq!(code, 400);
    assert!(msg.contains("ring-soft-mu035"), "lists the cases there are: {msg}");
    let case = std::fs::read_to_string("studies/cases/ball-oring-mu035.toml").unwrap();
    let data = "../../data/oring/synthetic-viton70-squeeze05.csv";
    assert!(case.contains(data), "the O-ring case names its data files");
    let evil = case.replace(data, "../../../../../../etc/passwd");
    let oring_study = std::fs::read_to_string("studies/oring-table10.toml").unwrap();
    let body = serde_json::json!({"study_toml": oring_study, "case_toml": evil});
    let (code, msg) = field_of(answer(agent().post(&s.url("/studies")).set("Content-Type", "application/json").send_string(&body.to_string())));
    assert_eq!(code, 400, "{msg}");
    assert!(msg.contains("outside the data directories"), "{msg}");

    // Body over the limit.
    let big = format!("{good}\n# {}\n", "x".repeat(70_000));
    assert_eq!(post(&s, "/studies", &big).0, 413);

    // A grid study sent to the optimiser, and the other way round.
    let (code, msg) = field_of(post(&s, "/studies/sf-bad/optimize", &good));
    assert_eq!(code, 400);
    assert!(msg.starts_with("optimizer |"), "{msg}");
    let opt = std::fs::read_to_string("studies/damper-optimize.toml").unwrap();
    let (code, msg) = field_of(post(&s, "/studies", &opt));
    assert_eq!(code, 400);
    assert!(msg.contains("/optimize"), "{msg}");
    // Nothing was queued by any of these.
    assert_eq!(get_json(&s, "/studies"), serde_json::json!([]));
    // While the shipped O-ring study, whose case reads data/oring/, is accepted.
    let (code, body) = post(&s, "/studies", &std::fs::read_to_string("studies/oring-table10.toml").unwrap());
    assert_eq!(code, 202, "{body}");
    assert_eq!(post(&s, "/studies/oring-table10/cancel", "").0, 202);
}

#[test]
fn an_inline_case_as_json_runs() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("serve.db");
    let s = Server::start(&db, &[]);
    let case: toml::Value = toml::from_str(&std::fs::read_to_string("studies/cases/ring-soft-mu035.toml").unwrap()).unwrap();
    let mut study: Value = serde_json::to_value(toml::from_str::<toml::Value>(&short_support_friction("sf-json")).unwrap()).unwrap();
    study["study"]["base_case"] = "inline".into();
    study["uncertain"][0]["values"] = serde_json::json!([0.35]);
    study["case"] = serde_json::to_value(case).unwrap();
    let (code, body) = answer(agent().post(&s.url("/studies")).set("Content-Type", "application/json").send_string(&study.to_string()));
    assert_eq!(code, 202, "{body}");
    let last = wait_finished(&s, "sf-json");
    assert_eq!((last["status"].as_str(), last["progress"]["done"].as_i64()), (Some("done"), Some(4)), "{last}");
}

#[test]
fn a_killed_server_resumes_its_study_and_runs_each_drop_once() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("serve.db");
    let mut s = Server::start(&db, &["--jobs", "1"]);
    let study = short_support_friction("sf-restart").replace("duration_s = 0.05", "duration_s = 0.15");
    assert_eq!(post(&s, "/studies", &study).0, 202);
    let done_before = loop {
        let v = get_json(&s, "/studies/sf-restart");
        let done = v["progress"]["done"].as_i64().unwrap();
        if done >= 2 {
            break done;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    s.kill();
    let finished_at = |db: &PathBuf| -> Vec<(i64, Option<String>)> {
        catcher::study::store::blocking(async {
            let pool = sqlx::SqlitePool::connect(&format!("sqlite://{}", db.display())).await.unwrap();
            sqlx::query_as::<_, (i64, Option<String>)>("SELECT id, summary_json FROM runs WHERE status = 'done' ORDER BY id").fetch_all(&pool).await.unwrap()
        })
    };
    let before = finished_at(&db);
    assert!(before.len() as i64 >= done_before && before.len() < 8, "killed mid-study: {} of 8 done", before.len());

    let s = Server::start(&db, &["--jobs", "2"]);
    let last = wait_finished(&s, "sf-restart");
    assert_eq!(last["status"], "done", "{last}");
    assert_eq!((last["progress"]["done"].as_i64(), last["progress"]["total"].as_i64()), (Some(8), Some(8)), "{last}");
    let after = finished_at(&db);
    assert_eq!(after.len(), 8);
    // The drops done before the kill were kept, not simulated again.
    for b in &before {
        assert!(after.contains(b), "run {} was simulated again after the restart", b.0);
    }
}

#[test]
fn cancel_stops_a_study_and_a_resubmission_resumes_it() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("serve.db");
    let s = Server::start(&db, &["--jobs", "1"]);
    let study = short_support_friction("sf-cancel").replace("duration_s = 0.05", "duration_s = 0.15");
    assert_eq!(post(&s, "/studies", &study).0, 202);
    while get_json(&s, "/studies/sf-cancel")["progress"]["done"].as_i64().unwrap() < 1 {
        std::thread::sleep(Duration::from_millis(20));
    }
    assert_eq!(post(&s, "/studies/sf-cancel/cancel", "").0, 202);
    let last = wait_finished(&s, "sf-cancel");
    assert_eq!(last["status"], "cancelled", "{last}");
    let done = last["progress"]["done"].as_i64().unwrap();
    assert!(done < 8, "cancelled after {done} of 8 runs");
    assert_eq!(last["progress"]["running"], 0, "claimed runs are given back: {last}");
    assert_eq!(post(&s, "/studies/sf-cancel/cancel", "").0, 409, "nothing left to cancel");
    assert_eq!(post(&s, "/studies", &study).0, 202);
    let last = wait_finished(&s, "sf-cancel");
    assert_eq!((last["status"].as_str(), last["progress"]["done"].as_i64()), (Some("done"), Some(8)), "{last}");
}

#[test]
fn a_full_queue_answers_429() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("serve.db");
    let s = Server::start(&db, &["--jobs", "1", "--max-queued", "1"]);
    let slow = short_support_friction("sf-q1").replace("duration_s = 0.05", "duration_s = 0.4");
    assert_eq!(post(&s, "/studies", &slow).0, 202);
    while get_json(&s, "/studies/sf-q1")["status"] == "queued" {
        std::thread::sleep(Duration::from_millis(10));
    }
    assert_eq!(post(&s, "/studies", &short_support_friction("sf-q2")).0, 202);
    let (code, body) = post(&s, "/studies", &short_support_friction("sf-q3"));
    assert_eq!(code, 429, "{body}");
    assert!(body.contains("--max-queued"), "{body}");
    // Cancelling the queued one frees the place.
    assert_eq!(post(&s, "/studies/sf-q2/cancel", "").0, 202);
    assert_eq!(get_json(&s, "/studies/sf-q2")["status"], "cancelled");
    assert_eq!(post(&s, "/studies", &short_support_friction("sf-q3")).0, 202);
    assert_eq!(post(&s, "/studies/sf-q1/cancel", "").0, 202);
}

#[test]
fn a_non_local_bind_needs_a_token_and_every_request_then_carries_it() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("serve.db");
    let out = Command::new(env!("CARGO_BIN_EXE_catcher")).args(["serve", "--db", db.to_str().unwrap(), "--bind", "0.0.0.0:0"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--token-file"), "{}", String::from_utf8_lossy(&out.stderr));

    let short = dir.path().join("short-token");
    std::fs::write(&short, "abc\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_catcher")).args(["serve", "--db", db.to_str().unwrap(), "--token-file", short.to_str().unwrap()]).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "a 3-character token is refused");

    let token = "0123456789abcdef0123456789abcdef";
    let file = dir.path().join("token");
    std::fs::write(&file, format!("{token}\n")).unwrap();
    let s = Server::start(&db, &["--bind", "0.0.0.0:0", "--token-file", file.to_str().unwrap()]);
    let port = s.base.rsplit(':').next().unwrap().to_string();
    let url = |p: &str| format!("http://127.0.0.1:{port}{p}");
    for path in ["/studies", "/openapi.json", "/events", "/studies/x/pareto", "/runs/1"] {
        assert_eq!(answer(agent().get(&url(path)).call()).0, 401, "{path} without a token");
        assert_eq!(answer(agent().get(&url(path)).set("Authorization", "Bearer wrong-token-0000000000").call()).0, 401, "{path} with a wrong token");
    }
    assert_eq!(answer(agent().post(&url("/studies")).send_string("x")).0, 401);
    assert_eq!(answer(agent().get(&url("/studies")).set("Authorization", &format!("Bearer {token}")).call()), (200, "[]".into()));
    // The page (no data in it) and the health check stay public.
    assert_eq!(answer(agent().get(&url("/")).call()).0, 200);
    assert_eq!(answer(agent().get(&url("/healthz")).call()).0, 200);
}

#[test]
fn the_openapi_document_describes_every_route() {
    let dir = tempfile::tempdir().unwrap();
    let s = Server::start(&dir.path().join("serve.db"), &[]);
    let doc = get_json(&s, "/openapi.json");
    assert!(doc["openapi"].as_str().unwrap().starts_with("3."), "{}", doc["openapi"]);
    let paths = doc["paths"].as_object().unwrap();
    for p in [
        "/studies", "/studies/{name}", "/studies/{name}/optimize", "/studies/{name}/cancel", "/studies/{name}/designs", "/studies/{name}/pareto",
        "/studies/{name}/map", "/studies/{name}/map.svg", "/studies/{name}/map.png", "/studies/{name}/map.csv", "/studies/{name}/pareto.svg",
        "/runs/{id}", "/runs/{id}/history.csv", "/events", "/studies/{name}/events", "/healthz",
    ] {
        assert!(paths.contains_key(p), "/openapi.json lacks {p}");
    }
    assert!(doc["components"]["schemas"]["StudySummary"]["properties"]["progress"].is_object());
    // The page and its assets are embedded.
    let (code, page) = get(&s, "/");
    assert_eq!(code, 200);
    assert!(page.contains("/assets/app.js") && page.contains("/assets/chart.umd.min.js"));
    for a in ["/assets/app.js", "/assets/style.css", "/assets/chart.umd.min.js"] {
        assert_eq!(get(&s, a).0, 200, "{a}");
    }
    assert_eq!(get(&s, "/assets/../Cargo.toml").0, 404);
}

/// The page in headless Chromium (tests/browser/page.mjs). Skipped, with the
/// reason printed, only where the browser or its driver is not installed
/// (`.ci/run` installs both).
#[test]
fn the_page_in_a_real_browser() {
    let chromium = std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into());
    let driver = Path::new("tests/browser/node_modules/playwright-core");
    let node = Command::new("node").arg("--version").output().is_ok_and(|o| o.status.success());
    let missing = [
        (!Path::new(&chromium).exists()).then(|| format!("no Chromium at {chromium} (apt-get install chromium)")),
        (!node).then(|| "no node".to_string()),
        (!driver.exists()).then(|| "no playwright-core (npm ci --prefix tests/browser)".to_string()),
    ];
    let missing: Vec<String> = missing.into_iter().flatten().collect();
    if !missing.is_empty() {
        eprintln!("SKIPPED the_page_in_a_real_browser: {}", missing.join("; "));
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let s = Server::start(&dir.path().join("serve.db"), &[]);
    let study = dir.path().join("short.toml");
    std::fs::write(&study, short_support_friction("sf-browser")).unwrap();
    let out_dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("browser");
    let out = Command::new("node")
        .args(["tests/browser/page.mjs", &format!("{}/", s.base), study.to_str().unwrap(), out_dir.to_str().unwrap()])
        .env("CHROMIUM", &chromium)
        .output()
        .unwrap();
    let log = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    eprintln!("{log}");
    assert!(out.status.success(), "the browser test failed:\n{log}");
    assert!(out_dir.join("page.png").exists());
    assert!(log.contains("clicked a Pareto point") && log.contains("contact-force plot with"));
}

/// A study the CLI ran into the store is listed and answered by the server
/// as one of its own, and there is nothing of it for the server to cancel.
#[test]
fn a_study_run_by_the_cli_is_served_from_the_same_store() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("shared.db");
    let study = dir.path().join("cli.toml");
    std::fs::write(&study, short_support_friction("sf-cli").replace("cases/ring-soft-mu035.toml", &format!("{}/studies/cases/ring-soft-mu035.toml", env!("CARGO_MANIFEST_DIR")))).unwrap();
    catcher(&["study", "run", study.to_str().unwrap(), "--db", db.to_str().unwrap(), "--quiet"]);
    let s = Server::start(&db, &[]);
    let listed = get_json(&s, "/studies");
    let row = listed.as_array().unwrap().iter().find(|x| x["name"] == "sf-cli").unwrap().clone();
    assert_eq!((row["status"].as_str(), row["kind"].is_null(), row["progress"]["done"].as_i64()), (Some("done"), true, Some(8)), "{row}");
    let cli: Value = serde_json::from_str(&catcher(&["pareto", "sf-cli", "--db", db.to_str().unwrap(), "--json"])).unwrap();
    assert_eq!(get_json(&s, "/studies/sf-cli/pareto"), cli);
    let (code, body) = post(&s, "/studies/sf-cli/cancel", "");
    assert_eq!(code, 409, "{body}");
    assert!(body.contains("not run by this server"), "{body}");
    assert_eq!(post(&s, "/studies/nobody/cancel", "").0, 404);
}

/// The service reads a multi-fidelity study as the CLI does: the truth by
/// default, another level or `all` on request, and an unknown level is a 400
/// naming the field.
#[test]
fn a_multi_fidelity_study_is_served_at_each_level() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("mf.db");
    let study = dir.path().join("mf.toml");
    let case = format!("{}/studies/cases/ring-soft-mu035.toml", env!("CARGO_MANIFEST_DIR"));
    std::fs::write(
        &study,
        format!(
            r#"[study]
name = "mf-serve"
base_case = "{case}"

[[design]]
path = "bearing.support.stiffness_n_per_m"
min = 5e7
max = 1e9
log = true

[[objective]]
metric = "peak_contact_force_n"
sense = "minimize"

[[fidelity]]
name = "short"
set = ["drop.duration_s=0.01"]
cost = 1

[[fidelity]]
name = "long"
set = ["drop.duration_s=0.02"]
cost = 3

[optimizer]
method = "bo"
budget = 14
"#
        ),
    )
    .unwrap();
    catcher(&["study", "optimize", study.to_str().unwrap(), "--db", db.to_str().unwrap(), "--quiet"]);
    let s = Server::start(&db, &[]);
    let d = db.to_str().unwrap();
    let count = |v: &Value| v["designs"].as_array().map(Vec::len).unwrap_or_else(|| panic!("{v}"));
    let mut sizes = Vec::new();
    for (query, flag) in [("", None), ("?fidelity=long", Some("long")), ("?fidelity=short", Some("short")), ("?fidelity=all", Some("all"))] {
        let served = get_json(&s, &format!("/studies/mf-serve/designs{query}"));
        let mut args = vec!["study", "show", "mf-serve", "--db", d, "--json"];
        if let Some(f) = flag {
            args.extend(["--fidelity", f]);
        }
        let cli: Value = serde_json::from_str(&catcher(&args)).unwrap();
        assert_eq!(served, cli, "designs{query}");
        let axes = "x=peak_contact_force_n&y=max_deflection_ratio&all=true";
        let pareto = get_json(&s, &format!("/studies/mf-serve/pareto?{axes}{}", query.replace('?', "&")));
        let mut args = vec!["pareto", "mf-serve", "--db", d, "--json", "--all", "--x", "peak_contact_force_n", "--y", "max_deflection_ratio"];
        if let Some(f) = flag {
            args.extend(["--fidelity", f]);
        }
        assert_eq!(pareto, serde_json::from_str::<Value>(&catcher(&args)).unwrap(), "pareto{query}");
        sizes.push(count(&served));
    }
    // The truth is the default; the levels partition the designs.
    assert_eq!(sizes[0], sizes[1]);
    assert!(sizes[1] >= 1 && sizes[2] > sizes[1], "{sizes:?}");
    assert_eq!(sizes[3], sizes[1] + sizes[2]);
    let runs = get_json(&s, "/studies/mf-serve/runs?fidelity=short");
    assert_eq!(runs.as_array().unwrap().len(), sizes[2]);
    let (code, body) = get(&s, "/studies/mf-serve/map?fidelity=medium");
    assert_eq!(code, 400, "{body}");
    let err: Value = serde_json::from_str(&body).unwrap();
    assert_eq!(err["field"], "fidelity", "{err}");
    assert!(err["error"].as_str().unwrap().contains("short, long"), "{err}");
}
