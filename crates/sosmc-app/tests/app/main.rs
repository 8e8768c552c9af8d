//! The lab's native tests, in one binary (each file a module): one link of egui and wgpu
//! instead of nine, which saves ~3 GB of debug binaries and minutes of linking in CI.

mod chattering;
mod combined_change;
mod files_and_playback;
mod firmware;
mod hook_and_link;
mod imports;
mod loop_panel;
mod margins;
mod mutation;
mod num_row;
mod pid;
mod questions;
mod reference_editor;
mod reproduce;
mod study;
mod super_twisting;
mod support;
mod sweep;
mod ui;
