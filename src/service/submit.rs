//! A submitted study: its text (TOML, or JSON of the same fields), its base
//! case (by name from the server's `cases/`, or inline), checked as the CLI
//! checks a study file before any run, and turned into a queued job.

use std::path::{Path, PathBuf};

use axum::http::{HeaderMap, StatusCode, header};
use serde_json::Value;

use super::error::{ApiError, ApiResult};
use super::state::AppState;
use crate::study::jobs::{JobKind, JobOptions, NewJob};
use crate::study::runner::LoadedStudy;
use crate::study::spec::StudySpec;

/// Where a submission's errors say they come from.
const ORIGIN: &str = "request body";

/// The study's and (if inline) the case's TOML text.
#[derive(Debug, Clone)]
pub struct Submission {
    pub study_toml: String,
    pub case_toml: Option<String>,
}

/// Reads a body: TOML as in `studies/` (any content type but JSON), or JSON:
/// `{"study_toml": "...", "case_toml": "..."}`, or the study's fields as a
/// JSON object with an optional `"case"` object holding the case's fields.
pub fn parse_body(headers: &HeaderMap, body: &[u8]) -> ApiResult<Submission> {
    let text = std::str::from_utf8(body).map_err(|_| ApiError::bad_request("body", "the body is not UTF-8 text"))?;
    let json = headers.get(header::CONTENT_TYPE).and_then(|v| v.to_str().ok()).is_some_and(|c| c.contains("json"));
    if !json {
        return Ok(Submission { study_toml: text.to_string(), case_toml: None });
    }
    let value: Value = serde_json::from_str(text).map_err(|e| ApiError::bad_request("body", format!("the body is not valid JSON: {e}")))?;
    let Value::Object(mut map) = value else {
        return Err(ApiError::bad_request("body", "expected a JSON object: the study's fields, or {\"study_toml\": \"...\"}"));
    };
    let text_field = |map: &mut serde_json::Map<String, Value>, key: &str| -> ApiResult<Option<String>> {
        match map.remove(key) {
            None | Some(Value::Null) => Ok(None),
            Some(Value::String(s)) => Ok(Some(s)),
            Some(other) => Err(ApiError::bad_request(key, format!("expected a string of TOML, found {other}"))),
        }
    };
    if let Some(study_toml) = text_field(&mut map, "study_toml")? {
        let case_toml = text_field(&mut map, "case_toml")?;
        return Ok(Submission { study_toml, case_toml });
    }
    let case_toml = match map.remove("case") {
        None | Some(Value::Null) => None,
        Some(case @ Value::Object(_)) => Some(to_toml("case", &case)?),
        Some(other) => return Err(ApiError::bad_request("case", format!("expected an object with the case's fields, found {other}"))),
    };
    Ok(Submission { study_toml: to_toml("study", &Value::Object(map))?, case_toml })
}

fn to_toml(field: &str, value: &Value) -> ApiResult<String> {
    toml::to_string(value).map_err(|e| ApiError::bad_request(field, format!("cannot be written as TOML: {e} (null values are not allowed)")))
}

/// The base case file a study names: `study.base_case` relative to the
/// studies directory (`cases/ring-fixed-mu035.toml`, as the shipped studies
/// write it), or a bare case name (`ring-fixed-mu035`) looked up in
/// `cases/`. It must lie under the studies directory.
fn base_case_path(data_dir: &Path, given: &str) -> ApiResult<PathBuf> {
    let field = "study.base_case";
    let bare = !given.contains('/') && !given.contains('\\') && !given.ends_with(".toml");
    let path = if bare { data_dir.join("cases").join(format!("{given}.toml")) } else { data_dir.join(given) };
    let available = || {
        let mut names: Vec<String> = std::fs::read_dir(data_dir.join("cases"))
            .map(|d| d.filter_map(|e| e.ok()?.file_name().to_str()?.strip_suffix(".toml").map(String::from)).collect())
            .unwrap_or_default();
        names.sort();
        names.join(", ")
    };
    let outside = || ApiError::bad_request(field, format!("'{given}' is outside the server's studies directory: name a case in cases/ ({})", available()));
    if Path::new(given).is_absolute() || Path::new(given).components().any(|c| matches!(c, std::path::Component::ParentDir)) {
        return Err(outside());
    }
    match path.canonicalize() {
        Ok(p) if p.starts_with(data_dir) && p.is_file() => Ok(p),
        Ok(p) if p.starts_with(data_dir) => Err(ApiError::bad_request(field, format!("'{given}' is not a case file (cases: {})", available()))),
        Ok(_) => Err(outside()),
        Err(_) => Err(ApiError::bad_request(field, format!("no case '{given}' on the server (cases: {})", available()))),
    }
}

/// Checks a submission as `catcher study run`/`optimize` checks a study file
/// (every error names its field) and makes the job to queue. `expected_name`
/// is the name in the URL of `POST /studies/{name}/optimize`.
pub async fn prepare(state: &AppState, sub: Submission, kind: JobKind, options: JobOptions, expected_name: Option<&str>) -> ApiResult<NewJob> {
    let spec = StudySpec::parse(&sub.study_toml, ORIGIN)?;
    let name = spec.study.name.clone();
    if let Some(expected) = expected_name {
        if expected != name {
            return Err(ApiError::bad_request("study.name", format!("'{name}' differs from the name in the URL, '{expected}'")));
        }
    }
    match (kind, &spec.optimizer) {
        (JobKind::Run, Some(_)) => {
            return Err(ApiError::bad_request(
                "optimizer",
                format!("study '{name}' has an [optimizer] section: submit it with POST /studies/{name}/optimize"),
            ));
        }
        (JobKind::Optimize, None) => {
            return Err(ApiError::bad_request("optimizer", format!("study '{name}' has no [optimizer] section: submit it with POST /studies")));
        }
        _ => {}
    }
    let (case_path, case_toml) = match sub.case_toml {
        Some(text) => (state.studies_dir.join("cases").join(format!("{name}.inline.toml")), text),
        None => {
            let path = base_case_path(&state.studies_dir, &spec.study.base_case.to_string_lossy())?;
            let text = std::fs::read_to_string(&path).map_err(|e| ApiError::internal(format!("cannot read {}: {e}", path.display())))?;
            (path, text)
        }
    };
    let data_dirs = state.data_dirs.clone();
    let (study_toml, path, text) = (sub.study_toml.clone(), case_path.clone(), case_toml.clone());
    let opts = options.clone();
    let loaded = tokio::task::spawn_blocking(move || -> ApiResult<LoadedStudy> {
        let loaded = LoadedStudy::from_parts(spec, study_toml, path, text, Some(&data_dirs))?;
        if kind == JobKind::Optimize {
            let o = crate::study::optimizer::OptimizeOptions { budget: opts.budget, batch: opts.batch, seed: opts.seed, ..Default::default() };
            crate::study::optimizer::resolve(&loaded, &o)?;
        }
        Ok(loaded)
    })
    .await
    .map_err(ApiError::internal)??;
    if kind == JobKind::Run {
        if let Some(stored) = state.store.spec_hash(&name).await? {
            if stored != loaded.hash() {
                return Err(ApiError::new(
                    StatusCode::CONFLICT,
                    format!("study '{name}' is stored with another spec, case or input data: delete it first (DELETE /studies/{name}) or rename the study"),
                ));
            }
        }
    }
    Ok(NewJob {
        study_name: name,
        kind,
        spec_toml: sub.study_toml,
        base_case_path: case_path.display().to_string(),
        base_case_toml: case_toml,
        options,
    })
}

/// The study a job runs, rebuilt from the texts it was queued with.
pub fn load_job(job: &crate::study::jobs::Job, data_dirs: &[PathBuf]) -> Result<LoadedStudy, crate::study::StudyError> {
    let spec = StudySpec::parse(&job.spec_toml, &format!("job {}", job.id))?;
    LoadedStudy::from_parts(spec, job.spec_toml.clone(), PathBuf::from(&job.base_case_path), job.base_case_toml.clone(), Some(data_dirs))
}
