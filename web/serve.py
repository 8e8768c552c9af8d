#!/usr/bin/env python3
"""Serves a folder (default: dist/) on 127.0.0.1 for the lab's web page.

Python's own `http.server`, with two changes that matter for a wasm app:
- `.wasm` is always served as `application/wasm` (whatever /etc/mime.types says),
  so the browser can compile it while it streams instead of after the download;
- `Cache-Control: no-cache`, so a rebuilt bundle is never shadowed by a cached one.

    python3 web/serve.py [--port N] [--dir DIR]

`--port 0` lets the kernel pick a free port. The first line printed is always
`serving http://127.0.0.1:PORT/`, which the end-to-end test reads to find it.
"""

import argparse
import functools
import http.server
import sys


class Handler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {
        **http.server.SimpleHTTPRequestHandler.extensions_map,
        ".wasm": "application/wasm",
        ".js": "text/javascript",
        ".mjs": "text/javascript",
        ".json": "application/json",
        ".html": "text/html; charset=utf-8",
    }

    def end_headers(self):
        self.send_header("Cache-Control", "no-cache")
        super().end_headers()

    def log_message(self, format, *args):
        if not QUIET:
            super().log_message(format, *args)


QUIET = False


def main():
    global QUIET
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--port", type=int, default=8080)
    ap.add_argument("--dir", default="dist")
    ap.add_argument("--quiet", action="store_true", help="no request log")
    args = ap.parse_args()
    QUIET = args.quiet
    handler = functools.partial(Handler, directory=args.dir)
    try:
        server = http.server.ThreadingHTTPServer(("127.0.0.1", args.port), handler)
    except OSError as e:
        print(f"serve.py: cannot listen on 127.0.0.1:{args.port}: {e}", file=sys.stderr)
        return 1
    print(f"serving http://127.0.0.1:{server.server_address[1]}/", flush=True)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
