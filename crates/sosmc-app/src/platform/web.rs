//! The browser's side of the platform (wasm32): the address bar's hash,
//! downloads, the file picker (its text arrives on a later frame, in the
//! inbox the app drains), and the page's document.
//!
//! May import: the lab (the hash it writes), egui, web-sys.

use super::Upload;
use crate::model::lab::{Lab, Side};
use sosmc::Scenario;
use std::cell::RefCell;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

/// What the address bar holds: both scenarios, the sides flown by the
/// firmware's build, and the hash they encode to.
type Written = ([Scenario; 2], [bool; 2], String);

thread_local! {
    /// What was last encoded into the address bar.
    static WRITTEN: RefCell<Option<Written>> = const { RefCell::new(None) };
    /// Files read since the app last looked, with what they are for.
    static INBOX: RefCell<Vec<(Upload, String)>> = const { RefCell::new(Vec::new()) };
}

pub(crate) fn document() -> Option<web_sys::Document> {
    web_sys::window()?.document()
}

/// At the end of each frame: keeps the address bar's hash on the current
/// experiment, so a copied address reopens it.
pub fn after_frame(lab: &Lab, ctx: &egui::Context) {
    // Writing the address bar on every drag frame would hit the browser's
    // rate limit on history updates: wait until the pointer is released.
    if ctx.input(|i| i.pointer.any_down()) {
        return;
    }
    let now = [lab.scenario(Side::A), lab.scenario(Side::B)];
    WRITTEN.with(|w| {
        let mut w = w.borrow_mut();
        let fw = lab.firmware_sides();
        let unchanged = w
            .as_ref()
            .is_some_and(|(sc, f, _)| sc[0] == *now[0] && sc[1] == *now[1] && *f == fw);
        if unchanged {
            return;
        }
        let hash = crate::model::hash::encode(lab);
        if set_location_hash(&hash).is_ok() {
            *w = Some((now.map(Clone::clone), fw, hash));
        }
    });
}

fn set_location_hash(hash: &str) -> Result<(), JsValue> {
    let w = web_sys::window().ok_or("no window")?;
    let url = format!("#{hash}");
    w.history()?
        .replace_state_with_url(&JsValue::NULL, "", Some(&url))
}

/// The address bar's hash (with its `#`), or "" when there is none.
pub fn location_hash() -> String {
    web_sys::window()
        .and_then(|w| w.location().hash().ok())
        .unwrap_or_default()
}

/// The page's address with `hash` as its fragment.
pub fn page_url_with_hash(hash: &str) -> String {
    let href = web_sys::window()
        .and_then(|w| w.location().href().ok())
        .unwrap_or_default();
    let base = href.split('#').next().unwrap_or("");
    format!("{base}#{hash}")
}

/// Offers a download of `text` as a file named `name`.
pub fn download(name: &str, mime: &str, text: &str) -> Result<(), String> {
    let f = || -> Result<(), JsValue> {
        let doc = document().ok_or("no document")?;
        let parts = js_sys::Array::of1(&JsValue::from_str(text));
        let opts = web_sys::BlobPropertyBag::new();
        opts.set_type(mime);
        let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &opts)?;
        let url = web_sys::Url::create_object_url_with_blob(&blob)?;
        let a: web_sys::HtmlAnchorElement = doc.create_element("a")?.dyn_into()?;
        a.set_href(&url);
        a.set_download(name);
        a.click();
        web_sys::Url::revoke_object_url(&url)?;
        Ok(())
    };
    f().map_err(|e| format!("{e:?}"))
}

/// Opens the browser's file picker for one text file of the `accept` types and
/// hands its text to `on_text` once read (on a later frame). An unreadable file
/// arrives as empty text, so the receiver reports the parse error.
pub fn pick_text_file(accept: &str, on_text: impl FnOnce(String) + 'static) {
    let f = || -> Result<(), JsValue> {
        let doc = document().ok_or("no document")?;
        let input: web_sys::HtmlInputElement = doc.create_element("input")?.dyn_into()?;
        input.set_type("file");
        input.set_accept(accept);
        let inp = input.clone();
        let on_change = Closure::once_into_js(move || {
            let Some(file) = inp.files().and_then(|l| l.get(0)) else {
                return;
            };
            wasm_bindgen_futures::spawn_local(async move {
                let text = wasm_bindgen_futures::JsFuture::from(file.text()).await;
                on_text(text.ok().and_then(|t| t.as_string()).unwrap_or_default());
            });
        });
        input.set_onchange(Some(on_change.unchecked_ref()));
        input.click();
        Ok(())
    };
    if let Err(e) = f() {
        log::error!("file upload failed: {e:?}");
    }
}

/// Opens the browser's file picker for one text file of the `accept` types;
/// its text arrives in [`take_uploads`] on a later frame (which `ctx` is
/// asked for).
pub fn upload(ctx: &egui::Context, accept: &str, what: Upload) {
    let ctx = ctx.clone();
    pick_text_file(accept, move |text| {
        INBOX.with(|i| i.borrow_mut().push((what, text)));
        ctx.request_repaint();
    });
}

/// The files read since the last call, in order.
pub fn take_uploads() -> Vec<(Upload, String)> {
    INBOX.with(|i| std::mem::take(&mut *i.borrow_mut()))
}

/// The browser has no folders: a staged folder is never made there.
pub enum Staged {}

impl Staged {
    pub fn target(&self) -> &std::path::Path {
        match *self {}
    }

    pub fn staging(&self) -> &std::path::Path {
        match *self {}
    }

    pub fn write(self, _report: &sosmc_report::Report) -> Result<(), String> {
        match self {}
    }
}

/// The browser has no folders: always refused (it offers the report as a download).
pub fn stage_folder(_dir: &std::path::Path, _force: bool) -> Result<Staged, super::StageError> {
    Err(super::StageError::Other(
        "the browser has no folders: it offers the report as a download".into(),
    ))
}

/// The browser has no folder dialog: None.
pub fn pick_folder(_title: &str) -> Option<std::path::PathBuf> {
    None
}

/// The browser has no file dialog: None (its files go through [`upload`]
/// and [`download`]).
pub fn dialog_path(_action: crate::model::files::FileAction) -> Option<std::path::PathBuf> {
    None
}

/// The browser has no file dialog: None (a reference CSV is an [`upload`]).
pub fn open_path(_title: &str, _filter: &str, _ext: &str) -> Option<std::path::PathBuf> {
    None
}

/// The browser reads no paths: Err naming the path (never asked: its
/// files arrive through [`upload`]).
pub fn read_text(path: &std::path::Path) -> Result<String, String> {
    Err(format!(
        "cannot read {}: the browser reads files it is given, not paths",
        path.display()
    ))
}

/// The browser writes no paths: Err naming the path (never asked: its
/// files leave through [`download`]).
pub fn write_text(path: &std::path::Path, _text: &str) -> Result<(), String> {
    Err(format!(
        "cannot write {}: the browser offers downloads, not paths",
        path.display()
    ))
}
