//! Security defaults: loopback unless a token is given; with a token, every
//! API request carries `Authorization: Bearer <token>` (the page and its
//! assets, which hold no data, and `/healthz` are public).

use std::net::SocketAddr;
use std::sync::Arc;

use axum::extract::{Request, State};
use axum::http::{StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

use super::error::ApiError;
use super::state::AppState;

/// Paths anyone may fetch.
fn public(path: &str) -> bool {
    path == "/" || path == "/healthz" || path.starts_with("/assets/")
}

pub async fn require_token(State(state): State<Arc<AppState>>, request: Request, next: Next) -> Response {
    let Some(token) = &state.token else { return next.run(request).await };
    if public(request.uri().path()) {
        return next.run(request).await;
    }
    let given = request.headers().get(header::AUTHORIZATION).and_then(|v| v.to_str().ok()).and_then(|v| v.strip_prefix("Bearer "));
    if given.is_some_and(|g| constant_time_eq(g.as_bytes(), token.as_bytes())) {
        return next.run(request).await;
    }
    let mut r = ApiError::new(StatusCode::UNAUTHORIZED, "this server needs `Authorization: Bearer <token>` (the token in its --token-file)").into_response();
    r.headers_mut().insert(header::WWW_AUTHENTICATE, header::HeaderValue::from_static("Bearer"));
    r
}

fn constant_time_eq(a: &[u8], b: &[u8]) -> bool {
    a.len() == b.len() && a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

/// The token of `--token-file`: its first line, at least 16 characters.
pub fn read_token(path: &std::path::Path) -> Result<String, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("--token-file: cannot read {}: {e}", path.display()))?;
    let token = text.lines().next().unwrap_or("").trim().to_string();
    if token.len() < 16 {
        return Err(format!("--token-file: the token in {} has {} characters; use at least 16 (e.g. `openssl rand -hex 32`)", path.display(), token.len()));
    }
    Ok(token)
}

/// Refuses a bind other than loopback without a token.
pub fn check_bind(addr: &SocketAddr, token: Option<&str>) -> Result<(), String> {
    if !addr.ip().is_loopback() && token.is_none() {
        return Err(format!("--bind {addr}: binding an address other than loopback needs --token-file (every request must then carry the token)"));
    }
    Ok(())
}
