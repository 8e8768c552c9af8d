#!/usr/bin/env bash
# The native window starts under Xvfb and draws something that is not blank.
#
#   tests/native_window.sh
#
# Builds sosmc-app (release, or the profile in $SOSMC_NATIVE_PROFILE: scripts/test
# passes `dev`, whose binary `cargo test --workspace` has just built), starts it on a virtual 1280×800 screen, takes a
# screenshot of the whole screen every second until the picture is not flat,
# writes it to target/native/window.png, and stops the app by its own PID.
# Fails when the app exits early or the screen stays blank for $TIMEOUT seconds.
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=scripts/lib.sh
source scripts/lib.sh

out_dir=target/native
shot=$out_dir/window.png
timeout_s=${SOSMC_NATIVE_TIMEOUT:-60}
# ImageMagick's standard deviation is normalised to 0..1; a solid fill is 0 and
# a bare egui panel with a few labels already gives ~0.05.
min_sd=${SOSMC_NATIVE_MIN_SD:-0.02}

if [[ ${1:-} == --inside-xvfb ]]; then
    # Runs inside xvfb-run: $DISPLAY is the virtual screen.
    bin=$2
    log=$out_dir/app.log
    "$bin" >"$log" 2>&1 &
    app=$!
    trap 'kill "$app" 2>/dev/null || true' EXIT
    t0=$SECONDS
    sd=0
    while ((SECONDS - t0 < timeout_s)); do
        sleep 1
        if ! kill -0 "$app" 2>/dev/null; then
            wait "$app" && rc=0 || rc=$?
            echo "native window: the app exited (status $rc) before drawing; its log:" >&2
            tail -n 40 "$log" >&2
            exit 1
        fi
        import -window root "$shot" 2>/dev/null || continue
        sd=$(convert "$shot" -colorspace Gray -format '%[fx:standard_deviation]' info:)
        if awk -v sd="$sd" -v min="$min_sd" 'BEGIN { exit !(sd > min) }'; then
            # One more second so the first frames' layout passes settle, then the real shot.
            sleep 1
            import -window root "$shot"
            sd=$(convert "$shot" -colorspace Gray -format '%[fx:standard_deviation]' info:)
            echo "native window: drew after $((SECONDS - t0)) s; screenshot $shot, grey std-dev $sd"
            kill "$app"
            wait "$app" 2>/dev/null || true
            trap - EXIT
            exit 0
        fi
    done
    echo "native window: the screen stayed blank for ${timeout_s} s (grey std-dev $sd ≤ $min_sd); $shot kept; app log:" >&2
    tail -n 40 "$log" >&2
    exit 1
fi

for tool in xvfb-run import convert; do
    command -v "$tool" >/dev/null || { echo "native window: $tool not found: run scripts/install-deps" >&2; exit 1; }
done
mkdir -p "$out_dir"
rm -f "$shot"
profile=${SOSMC_NATIVE_PROFILE:-release}
if [[ $profile == dev ]]; then
    # The binary `cargo test --workspace` builds for the app's integration
    # tests, with the whole workspace's unified features: a plain `cargo build`,
    # or `cargo test -p sosmc-app` alone (its own feature set), would recompile
    # eframe and the app (~2-3 min on 2 cores) for the same screenshot.
    cargo test --no-run --workspace
else
    cargo build --profile "$profile" -p sosmc-app --bin sosmc-app
fi
target_dir=$(cargo_target_dir)
# Cargo's output folder for the dev profile is `debug`.
[[ $profile == dev ]] && out_profile=debug || out_profile=$profile
bin=$target_dir/$out_profile/sosmc-app
[[ -x $bin ]] || { echo "native window: no $bin after the build" >&2; exit 1; }
export SOSMC_NATIVE_TIMEOUT=$timeout_s SOSMC_NATIVE_MIN_SD=$min_sd
exec xvfb-run -a -s "-screen 0 1280x800x24" "$0" --inside-xvfb "$bin"
