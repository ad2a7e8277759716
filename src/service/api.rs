//! The studies API: submit, list, inspect, cancel and delete studies, and
//! read their designs, Pareto fronts and green-region maps. Every answer is
//! built by the same library calls as the CLI's (`study::view`, `report`).

use std::sync::Arc;

use axum::Json;
use axum::body::Bytes;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::{IntoParams, ToSchema};

use super::error::{ApiError, ApiResult, ErrorBody};
use super::state::AppState;
use super::submit::{parse_body, prepare};
use super::summary::{StudySummary, study_summary, summaries};
use crate::study::jobs::{JobKind, JobOptions, Refused};
use crate::study::metrics::Metric;
use crate::study::view::{StudyView, map_csv};

type AppStateRef = State<Arc<AppState>>;

#[utoipa::path(get, path = "/healthz", tag = "service", responses((status = 200, description = "The server is up", body = String)))]
pub async fn healthz() -> &'static str {
    "ok\n"
}

#[utoipa::path(get, path = "/studies", tag = "studies", responses((status = 200, description = "Every stored or submitted study", body = [StudySummary])))]
pub async fn list_studies(State(state): AppStateRef) -> ApiResult<Json<Vec<StudySummary>>> {
    Ok(Json(summaries(&state).await?))
}

/// A study in full: its summary, its study file, and what can be plotted.
#[derive(Debug, Serialize, ToSchema)]
pub struct StudyDetail {
    #[serde(flatten)]
    pub summary: StudySummary,
    /// The study file as submitted.
    pub spec_toml: Option<String>,
    /// Design and uncertain parameter paths (the map's axes).
    pub parameters: Vec<String>,
    /// The objectives' metric names, in order (the Pareto front's default axes).
    pub objectives: Vec<String>,
    /// Every metric name a study stores.
    pub metrics: Vec<String>,
}

#[utoipa::path(get, path = "/studies/{name}", tag = "studies", params(("name" = String, Path, description = "Study name")),
    responses((status = 200, body = StudyDetail), (status = 404, body = ErrorBody)))]
pub async fn get_study(State(state): AppStateRef, Path(name): Path<String>) -> ApiResult<Json<StudyDetail>> {
    let summary = study_summary(&state, &name).await?.ok_or_else(|| unknown(&name))?;
    let spec_toml = match state.store.study(&name).await {
        Ok(row) => Some(row.spec_toml),
        Err(_) => state.store.latest_job(&name).await?.map(|j| j.spec_toml),
    };
    let spec = spec_toml.as_deref().and_then(|t| crate::study::spec::StudySpec::parse(t, &name).ok());
    let parameters = spec.as_ref().map_or(vec![], |s| s.design.iter().chain(&s.uncertain).map(|v| v.path.clone()).collect());
    let objectives = spec.as_ref().map_or(vec![], |s| s.objective.iter().map(|o| o.metric.clone()).collect());
    let metrics = Metric::ALL.iter().map(|m| m.column().to_string()).collect();
    Ok(Json(StudyDetail { summary, spec_toml, parameters, objectives, metrics }))
}

fn unknown(name: &str) -> ApiError {
    ApiError::not_found(format!("no study named '{name}' on this server (GET /studies lists them)"))
}

/// The optimiser's settings of `POST /studies/{name}/optimize` (default: the study file's).
#[derive(Debug, Deserialize, IntoParams)]
pub struct OptimizeQuery {
    /// Design evaluations in all.
    pub budget: Option<usize>,
    /// Designs per iteration.
    pub batch: Option<usize>,
    /// Random seed.
    pub seed: Option<u64>,
}

#[utoipa::path(post, path = "/studies", tag = "studies",
    request_body(content = String, description = "A study file (TOML, as in studies/), or JSON: the study's fields, or {\"study_toml\": ..., \"case_toml\": ...}",
        content_type = "application/toml"),
    responses((status = 202, description = "Queued; Location names the study", body = StudySummary),
        (status = 400, description = "Invalid study; the message names the field", body = ErrorBody),
        (status = 409, description = "The study is queued or running, or stored with another spec", body = ErrorBody),
        (status = 413, description = "Body over the limit"), (status = 429, description = "Too many queued jobs", body = ErrorBody)))]
pub async fn submit_run(State(state): AppStateRef, headers: HeaderMap, body: Bytes) -> ApiResult<Response> {
    let sub = parse_body(&headers, &body)?;
    let job = prepare(&state, sub, JobKind::Run, JobOptions::default(), None).await?;
    enqueue(&state, job).await
}

#[utoipa::path(post, path = "/studies/{name}/optimize", tag = "studies", params(("name" = String, Path, description = "Study name (as in the body)"), OptimizeQuery),
    request_body(content = String, description = "A study file with an [optimizer] section (TOML or JSON as for POST /studies)", content_type = "application/toml"),
    responses((status = 202, body = StudySummary), (status = 400, body = ErrorBody), (status = 409, body = ErrorBody), (status = 413), (status = 429, body = ErrorBody)))]
pub async fn submit_optimize(
    State(state): AppStateRef,
    Path(name): Path<String>,
    Query(q): Query<OptimizeQuery>,
    headers: HeaderMap,
    body: Bytes,
) -> ApiResult<Response> {
    let sub = parse_body(&headers, &body)?;
    let options = JobOptions { budget: q.budget, batch: q.batch, seed: q.seed };
    let job = prepare(&state, sub, JobKind::Optimize, options, Some(&name)).await?;
    enqueue(&state, job).await
}

async fn enqueue(state: &AppState, job: crate::study::jobs::NewJob) -> ApiResult<Response> {
    let name = job.study_name.clone();
    match state.store.enqueue(&job, state.max_queued).await? {
        Ok(_) => {}
        Err(Refused::Active) => return Err(ApiError::conflict(format!("study '{name}' is already queued or running (POST /studies/{name}/cancel stops it)"))),
        Err(Refused::QueueFull(n)) => {
            return Err(ApiError::new(StatusCode::TOO_MANY_REQUESTS, format!("{n} jobs are queued, this server's limit (--max-queued); retry when one has started")));
        }
    }
    state.wake_worker();
    let summary = study_summary(state, &name).await?.ok_or_else(|| ApiError::internal("the queued job is not listed"))?;
    Ok((StatusCode::ACCEPTED, [(header::LOCATION, format!("/studies/{name}"))], Json(summary)).into_response())
}

#[utoipa::path(post, path = "/studies/{name}/cancel", tag = "studies", params(("name" = String, Path, description = "Study name")),
    responses((status = 202, description = "Cancelled, or cancelling after the runs in flight", body = StudySummary), (status = 404, body = ErrorBody), (status = 409, body = ErrorBody)))]
pub async fn cancel_study(State(state): AppStateRef, Path(name): Path<String>) -> ApiResult<Response> {
    let Some(job) = state.store.latest_job(&name).await? else {
        if state.store.spec_hash(&name).await?.is_some() {
            return Err(ApiError::conflict(format!("study '{name}' was not run by this server (it is in the store, from the CLI): nothing to cancel here")));
        }
        return Err(unknown(&name));
    };
    if !job.status.is_active() {
        return Err(ApiError::conflict(format!("study '{name}' is {}: nothing to cancel", job.status.as_str())));
    }
    state.store.cancel_queued(job.id).await?;
    if let Some(c) = state.current().filter(|c| c.job_id == job.id) {
        c.cancel.cancel();
    }
    let summary = study_summary(&state, &name).await?.ok_or_else(|| unknown(&name))?;
    Ok((StatusCode::ACCEPTED, Json(summary)).into_response())
}

#[utoipa::path(delete, path = "/studies/{name}", tag = "studies", params(("name" = String, Path, description = "Study name")),
    responses((status = 204, description = "Deleted with its runs and jobs"), (status = 404, body = ErrorBody), (status = 409, description = "Running: cancel it first", body = ErrorBody)))]
pub async fn delete_study(State(state): AppStateRef, Path(name): Path<String>) -> ApiResult<StatusCode> {
    let job = state.store.latest_job(&name).await?;
    if let Some(j) = &job {
        if state.current().is_some_and(|c| c.job_id == j.id) {
            return Err(ApiError::conflict(format!("study '{name}' is running: POST /studies/{name}/cancel, then delete it")));
        }
        state.store.cancel_queued(j.id).await?;
    }
    let deleted = state.store.delete(&name).await?;
    state.store.delete_jobs(&name).await?;
    if !deleted && job.is_none() {
        return Err(unknown(&name));
    }
    Ok(StatusCode::NO_CONTENT)
}

/// The study's view at one fidelity level, as the CLI's `--fidelity`: none
/// given, the truth (the highest level); `all`, every level; else the level
/// of that name. An unknown level is a 400 naming the field.
async fn view_at(state: &AppState, name: &str, fidelity: Option<&str>) -> ApiResult<StudyView> {
    let mut view = StudyView::read(&state.store, name).await?;
    view.select_fidelity(fidelity).map_err(|e| match e {
        crate::study::StudyError::Query(m) => ApiError::bad_request("fidelity", m.trim_start_matches("--fidelity: ").to_string()),
        other => other.into(),
    })?;
    Ok(view)
}

#[derive(Debug, Deserialize, IntoParams)]
pub struct DesignsQuery {
    /// How many designs, best first (default: all).
    pub top: Option<usize>,
    /// Fidelity level of a multi-fidelity study (default: the truth; `all`: every level).
    pub fidelity: Option<String>,
}

#[utoipa::path(get, path = "/studies/{name}/designs", tag = "results", params(("name" = String, Path, description = "Study name"), DesignsQuery),
    responses((status = 200, description = "As `catcher study show NAME --json --top N`", body = Object), (status = 404, body = ErrorBody)))]
pub async fn designs(State(state): AppStateRef, Path(name): Path<String>, Query(q): Query<DesignsQuery>) -> ApiResult<Json<Value>> {
    let view = view_at(&state, &name, q.fidelity.as_deref()).await?;
    let top = q.top.unwrap_or(view.designs.len());
    Ok(Json(view.show_json(top)))
}

#[derive(Debug, Deserialize, IntoParams)]
pub struct RunsQuery {
    /// Only the runs of this design.
    pub design: Option<i64>,
    /// Fidelity level of a multi-fidelity study (default: the truth; `all`: every level).
    pub fidelity: Option<String>,
}

#[utoipa::path(get, path = "/studies/{name}/runs", tag = "results", params(("name" = String, Path, description = "Study name"), RunsQuery),
    responses((status = 200, description = "Runs with status, parameters and metrics", body = [Object]), (status = 404, body = ErrorBody)))]
pub async fn study_runs(State(state): AppStateRef, Path(name): Path<String>, Query(q): Query<RunsQuery>) -> ApiResult<Json<Value>> {
    let view = view_at(&state, &name, q.fidelity.as_deref()).await?;
    let runs: Vec<_> = view.runs.iter().filter(|r| q.design.is_none_or(|d| r.design_index == d)).collect();
    Ok(Json(serde_json::to_value(runs).map_err(ApiError::internal)?))
}

#[derive(Debug, Deserialize, IntoParams)]
pub struct ParetoQuery {
    /// Metric on the x axis (default: the first objective).
    pub x: Option<String>,
    /// Metric on the y axis (default: the second objective).
    pub y: Option<String>,
    /// Include dominated and infeasible designs.
    #[serde(default)]
    pub all: bool,
    /// Fidelity level of a multi-fidelity study (default: the truth; `all`: every level).
    pub fidelity: Option<String>,
}

#[utoipa::path(get, path = "/studies/{name}/pareto", tag = "results", params(("name" = String, Path, description = "Study name"), ParetoQuery),
    responses((status = 200, description = "As `catcher pareto NAME --json`", body = Object), (status = 400, body = ErrorBody), (status = 404, body = ErrorBody)))]
pub async fn pareto(State(state): AppStateRef, Path(name): Path<String>, Query(q): Query<ParetoQuery>) -> ApiResult<Json<Value>> {
    let view = view_at(&state, &name, q.fidelity.as_deref()).await?;
    let p = view.pareto(q.x.as_deref(), q.y.as_deref(), ["x", "y"])?;
    Ok(Json(view.pareto_json(&p, q.all)))
}

#[utoipa::path(get, path = "/studies/{name}/pareto.svg", tag = "results", params(("name" = String, Path, description = "Study name"), ParetoQuery),
    responses((status = 200, content_type = "image/svg+xml", body = String), (status = 400, body = ErrorBody)))]
pub async fn pareto_svg(state: AppStateRef, name: Path<String>, q: Query<ParetoQuery>) -> ApiResult<Response> {
    pareto_plot(state, name, q, "svg").await
}

#[utoipa::path(get, path = "/studies/{name}/pareto.png", tag = "results", params(("name" = String, Path, description = "Study name"), ParetoQuery),
    responses((status = 200, content_type = "image/png", body = Vec<u8>), (status = 400, body = ErrorBody)))]
pub async fn pareto_png(state: AppStateRef, name: Path<String>, q: Query<ParetoQuery>) -> ApiResult<Response> {
    pareto_plot(state, name, q, "png").await
}

async fn pareto_plot(State(state): AppStateRef, Path(name): Path<String>, Query(q): Query<ParetoQuery>, ext: &'static str) -> ApiResult<Response> {
    let view = view_at(&state, &name, q.fidelity.as_deref()).await?;
    let p = view.pareto(q.x.as_deref(), q.y.as_deref(), ["x", "y"])?;
    render(&format!("pareto.{ext}"), move |dir| crate::report::write_pareto_plot(dir, &name, &p.entries, p.x.0, p.y.0).map(|_| ())).await
}

#[derive(Debug, Deserialize, IntoParams)]
pub struct MapQuery {
    /// Parameter on the x axis (default: the first design variable).
    pub x: Option<String>,
    /// Parameter on the y axis (default: the second design variable, else the first uncertain one).
    pub y: Option<String>,
    /// Fidelity level of a multi-fidelity study (default: the truth; `all`: every level).
    pub fidelity: Option<String>,
}

fn map_axes(view: &StudyView, q: &MapQuery) -> ApiResult<(String, String)> {
    let params: Vec<String> = view.spec.design.iter().chain(&view.spec.uncertain).map(|v| v.path.clone()).collect();
    let pick = |given: &Option<String>, k: usize, field: &str| {
        given.clone().or_else(|| params.get(k).cloned()).ok_or_else(|| ApiError::bad_request(field, format!("give {field}: the study has fewer than {} parameters", k + 1)))
    };
    Ok((pick(&q.x, 0, "x")?, pick(&q.y, 1, "y")?))
}

#[utoipa::path(get, path = "/studies/{name}/map", tag = "results", params(("name" = String, Path, description = "Study name"), MapQuery),
    responses((status = 200, description = "As map.json of `catcher map NAME --x X --y Y`", body = Object), (status = 400, body = ErrorBody), (status = 404, body = ErrorBody)))]
pub async fn map(State(state): AppStateRef, Path(name): Path<String>, Query(q): Query<MapQuery>) -> ApiResult<Json<Value>> {
    let view = view_at(&state, &name, q.fidelity.as_deref()).await?;
    let (x, y) = map_axes(&view, &q)?;
    Ok(Json(serde_json::to_value(view.map(&x, &y)?).map_err(ApiError::internal)?))
}

#[utoipa::path(get, path = "/studies/{name}/map.csv", tag = "results", params(("name" = String, Path, description = "Study name"), MapQuery),
    responses((status = 200, content_type = "text/csv", description = "As map.csv of `catcher map`", body = String), (status = 400, body = ErrorBody)))]
pub async fn map_csv_file(State(state): AppStateRef, Path(name): Path<String>, Query(q): Query<MapQuery>) -> ApiResult<Response> {
    let view = view_at(&state, &name, q.fidelity.as_deref()).await?;
    let (x, y) = map_axes(&view, &q)?;
    let csv = map_csv(&view.map(&x, &y)?);
    Ok(([(header::CONTENT_TYPE, "text/csv; charset=utf-8"), (header::CONTENT_DISPOSITION, "attachment; filename=\"map.csv\"")], csv).into_response())
}

#[utoipa::path(get, path = "/studies/{name}/map.svg", tag = "results", params(("name" = String, Path, description = "Study name"), MapQuery),
    responses((status = 200, content_type = "image/svg+xml", body = String), (status = 400, body = ErrorBody)))]
pub async fn map_svg(state: AppStateRef, name: Path<String>, q: Query<MapQuery>) -> ApiResult<Response> {
    map_plot(state, name, q, "svg").await
}

#[utoipa::path(get, path = "/studies/{name}/map.png", tag = "results", params(("name" = String, Path, description = "Study name"), MapQuery),
    responses((status = 200, content_type = "image/png", body = Vec<u8>), (status = 400, body = ErrorBody)))]
pub async fn map_png(state: AppStateRef, name: Path<String>, q: Query<MapQuery>) -> ApiResult<Response> {
    map_plot(state, name, q, "png").await
}

async fn map_plot(State(state): AppStateRef, Path(name): Path<String>, Query(q): Query<MapQuery>, ext: &'static str) -> ApiResult<Response> {
    let view = view_at(&state, &name, q.fidelity.as_deref()).await?;
    let (x, y) = map_axes(&view, &q)?;
    let grid = view.map(&x, &y)?;
    let fields = view.map_fields(&grid);
    render(&format!("map.{ext}"), move |dir| crate::report::write_map_plots(dir, &grid, &fields).map(|_| ())).await
}

/// Draws a plot with the CLI's plot writer into a private folder and answers with the file `file`.
async fn render(
    file: &str,
    draw: impl FnOnce(&std::path::Path) -> Result<(), Box<dyn std::error::Error>> + Send + 'static,
) -> ApiResult<Response> {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("catcher-serve-{}-{n}", std::process::id()));
    let path = dir.join(file);
    let bytes = tokio::task::spawn_blocking(move || {
        let out = std::fs::create_dir_all(&dir).map_err(|e| e.to_string()).and_then(|_| draw(&dir).map_err(|e| e.to_string())).and_then(|_| std::fs::read(&path).map_err(|e| e.to_string()));
        let _ = std::fs::remove_dir_all(&dir);
        out
    })
    .await
    .map_err(ApiError::internal)?
    .map_err(|e| ApiError::bad_request("plot", e))?;
    let kind = if file.ends_with(".png") { "image/png" } else { "image/svg+xml" };
    Ok(([(header::CONTENT_TYPE, kind)], bytes).into_response())
}
