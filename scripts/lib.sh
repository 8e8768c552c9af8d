# shellcheck shell=bash
# Helpers shared by the scripts in this folder (sourced, not run).

# Colour only on a terminal: CI logs stay plain text.
if [[ -t 1 ]]; then
    _bold=$'\033[1m' _red=$'\033[31m' _green=$'\033[32m' _plain=$'\033[0m'
else
    _bold='' _red='' _green='' _plain=''
fi

# A visible heading for each step, so a log shows where time went.
step() {
    printf '\n%s==> %s%s\n' "$_bold" "$*" "$_plain"
}

warn() {
    printf '%swarning:%s %s\n' "$_red" "$_plain" "$*" >&2
}

die() {
    printf '%serror:%s %s\n' "$_red" "$_plain" "$*" >&2
    exit 1
}

# The wasm-bindgen version pinned in Cargo.lock: the CLI must equal it exactly,
# or wasm-bindgen refuses the module ("schema version mismatch").
wasm_bindgen_version() {
    awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock
}

# Cargo's target folder for this workspace (CARGO_TARGET_DIR or config honoured).
cargo_target_dir() {
    cargo metadata --format-version 1 --no-deps |
        python3 -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])'
}

# A free TCP port on 127.0.0.1 (the kernel picks it).
free_port() {
    python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

# wasm-bindgen and wasm-bindgen-test-runner on PATH at the Cargo.lock version.
wasm_bindgen_cli_ok() {
    local have
    have=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
    [[ $have == "$(wasm_bindgen_version)" ]] && command -v wasm-bindgen-test-runner >/dev/null 2>&1
}

# Milliseconds since the epoch (bash 5's EPOCHREALTIME; its decimal point follows the locale).
ms_now() {
    local t=${EPOCHREALTIME//[.,]/}
    echo $((t / 1000))
}

# 12345 -> "12.3 s"
fmt_s() {
    printf '%d.%d s' $(($1 / 1000)) $((($1 % 1000) / 100))
}

# timing NAME MS [NOTE]: one part's wall time, appended to $SOSMC_TIMINGS (a
# tab-separated file that scripts/web prints as its summary) when that is set.
timing() {
    [[ -n ${SOSMC_TIMINGS:-} ]] || return 0
    printf '%s\t%s\t%s\n' "$1" "$2" "${3:-}" >>"$SOSMC_TIMINGS"
}

# timing_table TITLE TOTAL_MS: prints the parts recorded in $SOSMC_TIMINGS.
timing_table() {
    local name ms note
    echo
    echo "$1"
    while IFS=$'\t' read -r name ms note; do
        printf '  %-28s %9s  %s\n' "$name" "$(fmt_s "$ms")" "$note"
    done <"$SOSMC_TIMINGS"
    printf '  %-28s %9s\n' "total" "$(fmt_s "$2")"
}
