//! A millisecond clock for the status line ("sim 4.2 ms · frame 6.1 ms").
//!
//! `std::time::Instant` panics on `wasm32-unknown-unknown`, so the browser
//! build reads `performance.now()` instead.

/// Milliseconds since an arbitrary origin, monotonic.
#[cfg(not(target_arch = "wasm32"))]
pub fn now_ms() -> f64 {
    use std::sync::OnceLock;
    use std::time::Instant;
    static ORIGIN: OnceLock<Instant> = OnceLock::new();
    let origin = ORIGIN.get_or_init(Instant::now);
    origin.elapsed().as_secs_f64() * 1e3
}

/// Milliseconds since the page loaded (`performance.now()`, falling back to `Date.now()`).
#[cfg(target_arch = "wasm32")]
pub fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or_else(js_sys::Date::now, |p| p.now())
}
