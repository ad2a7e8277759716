//! Server-sent events: a study's summary each time its status or progress
//! changes, so pages and scripts need not poll. A new subscriber first gets
//! every (or its study's) current summary.

use std::convert::Infallible;
use std::sync::Arc;

use axum::extract::{Path, State};
use axum::response::sse::{Event, KeepAlive, Sse};
use tokio_stream::StreamExt;
use tokio_stream::wrappers::BroadcastStream;

use super::error::ApiResult;
use super::state::AppState;
use super::summary::{StudySummary, summaries};

fn event(s: &StudySummary) -> Result<Event, Infallible> {
    Ok(Event::default().event("study").data(serde_json::to_string(s).unwrap_or_default()))
}

async fn stream(state: Arc<AppState>, only: Option<String>) -> ApiResult<Sse<impl tokio_stream::Stream<Item = Result<Event, Infallible>>>> {
    let rx = state.events.subscribe();
    let now: Vec<StudySummary> = summaries(&state).await?.into_iter().filter(|s| only.as_ref().is_none_or(|n| &s.name == n)).collect();
    let first = tokio_stream::iter(now.iter().map(event).collect::<Vec<_>>());
    let live = BroadcastStream::new(rx).filter_map(move |m| match m {
        Ok(s) if only.as_ref().is_none_or(|n| &s.name == n) => Some(event(&s)),
        _ => None,
    });
    Ok(Sse::new(first.chain(live)).keep_alive(KeepAlive::default()))
}

#[utoipa::path(get, path = "/events", tag = "events",
    responses((status = 200, content_type = "text/event-stream", description = "`study` events: a StudySummary as JSON, on every change", body = StudySummary)))]
pub async fn all_events(State(state): State<Arc<AppState>>) -> ApiResult<Sse<impl tokio_stream::Stream<Item = Result<Event, Infallible>>>> {
    stream(state, None).await
}

#[utoipa::path(get, path = "/studies/{name}/events", tag = "events", params(("name" = String, Path, description = "Study name")),
    responses((status = 200, content_type = "text/event-stream", description = "`study` events of this study", body = StudySummary)))]
pub async fn study_events(State(state): State<Arc<AppState>>, Path(name): Path<String>) -> ApiResult<Sse<impl tokio_stream::Stream<Item = Result<Event, Infallible>>>> {
    stream(state, Some(name)).await
}
