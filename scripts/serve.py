#!/usr/bin/env python3
"""Serve a directory (dist/) on 127.0.0.1 the way an embedding host needs it.

Every response carries `Access-Control-Allow-Origin: *`, so another site's page can load
`embed/pglab-sim.js`, the modules it imports, the wasm glue and the .wasm itself (a module
script and a `fetch` from another origin are refused without it); .wasm is served as
`application/wasm`, so it compiles while it downloads.

    python3 scripts/serve.py [--port 8000] [--directory dist]

It prints the address it serves on first (port 0 takes a free port: the tests do).
"""

import argparse
import functools
import http.server


class Handler(http.server.SimpleHTTPRequestHandler):
    """Static files, each with the header a page of another origin needs to use them."""

    extensions_map = {
        **http.server.SimpleHTTPRequestHandler.extensions_map,
        ".wasm": "application/wasm",
        ".js": "text/javascript",
        ".mjs": "text/javascript",
        ".json": "application/json",
        ".svg": "image/svg+xml",
        ".woff2": "font/woff2",
    }

    def end_headers(self):
        self.send_header("Access-Control-Allow-Origin", "*")
        super().end_headers()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--port", type=int, default=8000)
    parser.add_argument("--bind", default="127.0.0.1")
    parser.add_argument("--directory", default="dist")
    args = parser.parse_args()
    handler = functools.partial(Handler, directory=args.directory)
    with http.server.ThreadingHTTPServer((args.bind, args.port), handler) as server:
        host, port = server.server_address[:2]
        print(f"pglab: serving {args.directory} at http://{host}:{port}/", flush=True)
        server.serve_forever()


if __name__ == "__main__":
    main()
