//! One drop of a study: its `summary.json` and its history.

use std::path::PathBuf;
use std::sync::Arc;

use axum::Json;
use axum::extract::{Path, State};
use axum::http::header;
use axum::response::{IntoResponse, Response};
use serde_json::Value;

use super::error::{ApiError, ApiResult, ErrorBody};
use super::state::AppState;
use crate::study::runner::LoadedStudy;
use crate::study::spec::StudySpec;
use crate::study::store::{RunDetail, RunTask};

async fn detail(state: &AppState, id: i64) -> ApiResult<RunDetail> {
    state.store.run_detail(id).await?.ok_or_else(|| ApiError::not_found(format!("no run with id {id} (GET /studies/NAME/runs lists a study's runs)")))
}

#[utoipa::path(get, path = "/runs/{id}", tag = "runs", params(("id" = i64, Path, description = "Run id")),
    responses((status = 200, description = "summary.json of the drop, as `catcher simulate` writes it", body = Object), (status = 404, body = ErrorBody)))]
pub async fn run_summary(State(state): State<Arc<AppState>>, Path(id): Path<i64>) -> ApiResult<Json<Value>> {
    let d = detail(&state, id).await?;
    let Some(text) = d.summary_json else {
        let why = d.run.error.unwrap_or_else(|| format!("it is {}", d.run.status));
        return Err(ApiError::not_found(format!("run {id} of study '{}' has no summary: {why}", d.study_name)));
    };
    Ok(Json(serde_json::from_str(&text).map_err(ApiError::internal)?))
}

#[utoipa::path(get, path = "/runs/{id}/history.csv", tag = "runs", params(("id" = i64, Path, description = "Run id")),
    responses((status = 200, content_type = "text/csv", description = "Decimated time history (1 kHz), recomputed if the store has none", body = String),
        (status = 404, body = ErrorBody)))]
pub async fn run_history(State(state): State<Arc<AppState>>, Path(id): Path<i64>) -> ApiResult<Response> {
    let d = detail(&state, id).await?;
    let csv = match state.store.history(id).await? {
        Some(csv) => csv,
        None => recompute(&state, d).await?,
    };
    Ok(([(header::CONTENT_TYPE, "text/csv; charset=utf-8")], csv).into_response())
}

/// Simulates the run again from its study's stored texts (a store written
/// without histories, or a run whose history was dropped).
async fn recompute(state: &AppState, d: RunDetail) -> ApiResult<String> {
    let spec = StudySpec::parse(&d.spec_toml, &d.study_name)?;
    let path = match state.store.latest_job(&d.study_name).await? {
        Some(j) => PathBuf::from(j.base_case_path),
        None => state.studies_dir.join(&spec.study.base_case),
    };
    let data_dirs = state.data_dirs.clone();
    let id = d.run.id;
    tokio::task::spawn_blocking(move || -> ApiResult<String> {
        let study = LoadedStudy::from_parts(spec, d.spec_toml, path, d.base_case_toml, Some(&data_dirs))?;
        let task = RunTask { id, design_index: d.run.design_index, sample_index: d.run.sample_index, design: d.run.design, sample: d.run.sample };
        let outcome = study.simulate(&task);
        outcome.history_csv.map(|(_, csv)| csv).ok_or_else(|| ApiError::not_found(format!("run {id} has no history: {}", outcome.error.unwrap_or_default())))
    })
    .await
    .map_err(ApiError::internal)?
}
