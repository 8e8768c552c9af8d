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

die() {
    printf '%serror:%s %s\n' "$_red" "$_plain" "$*" >&2
    exit 1
}

# The wasm-bindgen version pinned in Cargo.lock: the CLI must equal it exactly,
# or wasm-bindgen refuses the module ("schema version mismatch").
wasm_bindgen_version() {
    awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock
}

# A free TCP port on 127.0.0.1 (the kernel picks it).
free_port() {
    python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}
