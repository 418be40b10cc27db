"""Every core: one explorer process per core behind nginx (what ``make serve`` runs).

A session's page is built on its process's event loop, one visitor after
another, so one process serves a class at the speed of one core. Here N
``panel serve`` processes listen on loopback ports and Debian's nginx in front
of them balances new pages by least connections. A page's websocket must reach
the process that built the page (else that process builds the whole page a
second time, from the session token): nginx answers each page with a cookie
naming the process that served it, and sends the page's websocket there.
nginx also serves Bokeh's and Panel's static files itself (when its workers may
read them), so a new browser's ~4 MB of JavaScript and CSS costs the app processes
nothing, and sends the big ones gzipped from copies made at start (``precompress``):
1.0 MB goes over the network per new browser instead of 3.95 MB (a class of 30 on
one Wi-Fi: 31 MB, not 119). Each process keeps ``app.serving.pool.pages_per_process`` pages
built ahead.

A class (app.classroom) lives in one process: nginx sends a page whose address names a
class (``?class=CODE``) to the process whose class it is, read off the code's first
character (each process, started with ``SPH1D_REPLICA=i/N``, makes codes whose first
character is its own), and the page's websocket follows its cookie there. So a class
of 60 shares one process's runs, and a student cannot tell which process it landed on.

Why not ``panel serve --num-procs N``: its children share one listening
socket, so a page and its websocket land in different processes as often as
not (holoviz/panel#6678), and every such visitor's page is built twice.

    python -m app.serving.cluster --port 5006 --address localhost          # serve
    python -m app.serving.cluster --nginx-config --backend app1:5006 ...   # print a proxy config

Without nginx on the machine it says so and serves with one process.
"""

import argparse
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from . import pool
from .replicas import first_letters
from .server import await_liveness, free_port, serve_args, start_server, stop_server, wait_pool_full

COOKIE = "sph1d_replica"


def _static_dirs():
    """(URL prefix, folder) of the static files the page loads: Panel's, then Bokeh's."""
    import bokeh
    import panel
    return [("/static/extensions/panel/", Path(panel.__file__).parent / "dist"),
            ("/static/", Path(bokeh.__file__).parent / "server" / "static")]


#: the static files a new browser downloads that are worth compressing (~2.9 MB of the
#: page's JavaScript and CSS), by URL prefix, as globs in that prefix's folder (a test
#: checks every big file of the page against this list)
GZIP_GLOBS = {"/static/extensions/panel/": ("panel.min.js", "bundled/font-awesome/css/all.min.css",
                                            "bundled/reactiveesm/es-module-shims@*/dist/es-module-shims.min.js"),
              "/static/": ("js/bokeh.min.js", "js/bokeh-widgets.min.js", "js/bokeh-tables.min.js",
                           "js/bokeh-gl.min.js")}
GZIP_MIN_BYTES = 20_000


def precompress(run_dir):
    """gzip copies of the page's big static files under ``run_dir``/gz, each beside a
    link to its original: {URL path: that link}. nginx serves the copy (gzip_static)
    to a browser that accepts gzip, the original to one that does not. Compressed
    once when the cluster starts (1-2 s), not per visitor: on the fly, nginx's one
    worker spent ~0.1 s of CPU per new browser, 3 s for a room of 30."""
    import gzip
    out = {}
    for prefix, folder in _static_dirs():
        for pattern in GZIP_GLOBS.get(prefix, ()):
            for src in sorted(Path(folder).glob(pattern)):
                if src.stat().st_size < GZIP_MIN_BYTES:
                    continue
                url = prefix + src.relative_to(folder).as_posix()
                if url in out:
                    continue
                link = Path(run_dir) / "gz" / url.lstrip("/")
                link.parent.mkdir(parents=True, exist_ok=True)
                link.symlink_to(src.resolve())
                with gzip.open(f"{link}.gz", "wb", compresslevel=6) as z:
                    z.write(src.read_bytes())
                out[url] = link
    for d in [Path(run_dir) / "gz", *(Path(run_dir) / "gz").rglob("*")]:
        if not d.is_symlink():  # nginx's workers (nobody) read the folders and the .gz files
            d.chmod(0o755 if d.is_dir() else 0o644)
    return out


def _world_readable(folder):
    """Whether any user can read ``folder``: every folder above it lets others through.
    nginx's workers run as another user than its master when that is root (nobody);
    a virtual environment under a private folder (mktemp -d: 0700) is not theirs to read."""
    path = Path(folder).resolve()
    for p in [path, *path.parents]:
        mode = p.stat().st_mode
        if not mode & 0o001 or (p == path and not mode & 0o004):
            return False
    return True


def nginx_config(backends, listen, run_dir=None, static=True, worker_user=None, tls=None, comment="",
                 gzipped=None):
    """nginx.conf text: ``listen`` ("host:port" or port) in front of ``backends`` ("host:port").

    Pages go to the backend with the fewest connections (least_conn); only pages do:
    /liveness and the static files the apps serve go through a round-robin group of
    their own, since with them in the same group a health probe every 50 ms set the
    pages' turn (nginx counts no websocket, which goes straight to its backend, so
    the pages' backends tie and take turns): 14-16 of a room's first pages in a row
    went to one process, past its page pool, while the other's sat ready. The answer
    sets a cookie with the backend's address, and a websocket request carrying it
    goes to that backend (a map of the known addresses: a forged cookie reaches
    no other host). ``run_dir``: where nginx keeps its pid, logs and temp files
    (None: nginx's defaults, as in a container). ``tls``: (certificate, key) files:
    nginx ends TLS, and the replicas (``--use-xheaders``) see the visitor's scheme and
    address in its X-Forwarded headers. ``gzipped``: precompress()'s {URL path: file}
    for the static files nginx serves itself. Static files from the apps (``static``
    False: another machine has them) are compressed on the fly, at the fastest level."""
    servers = "\n".join(f"    server {b} max_fails=2 fail_timeout=5s;" for b in backends)
    classes = "\n".join(f'    "~*^[{first_letters(k, len(backends))}]" {b};' for k, b in enumerate(backends))
    sticky = "\n".join(f'    "~*^websocket:{b.replace(".", "[.]")}$" {b};' for b in backends)
    paths = ""
    if run_dir is not None:
        kinds = ("client_body", "proxy", "fastcgi", "uwsgi", "scgi")
        paths = "\n".join(f"  {k}_temp_path {run_dir}/{k};" for k in kinds)
    proxy = """      proxy_http_version 1.1;
      proxy_set_header Upgrade $http_upgrade;
      proxy_set_header Connection $connection_upgrade;
      proxy_set_header Host $http_host;
      proxy_set_header X-Real-IP $remote_addr;
      proxy_set_header X-Forwarded-For $proxy_add_x_forwarded_for;
      proxy_set_header X-Forwarded-Proto $scheme;
      proxy_buffering off;
      proxy_read_timeout 1h;
      add_header X-Sph1d-Replica $upstream_addr always;"""
    other = f"""    location = /liveness {{
      proxy_pass http://sph1d_other;
{proxy}
    }}"""
    if static and all(_world_readable(folder) for _, folder in _static_dirs()):
        statics = "\n".join(f"""    location = {url} {{
      alias {path};
      gzip_static on;
      gzip_vary on;
      expires 1d;
    }}""" for url, path in (gzipped or {}).items())
        statics += "\n" + "\n".join(f"""    location {prefix} {{
      alias {folder}/;
      expires 1d;
      access_log off;
    }}""" for prefix, folder in _static_dirs())
    else:  # served by the apps (nginx's workers cannot read them, or another machine has them)
        statics = f"""    location /static/ {{
      proxy_pass http://sph1d_other;
{proxy}
      gzip on;
      gzip_comp_level 1;
      gzip_proxied any;
      gzip_vary on;
      gzip_min_length 1024;
      gzip_types application/javascript text/javascript text/css application/json image/svg+xml;
    }}"""
    statics = other + "\n" + statics
    head = [f"# {line}" for line in comment.splitlines()]
    head += [f"pid {run_dir}/nginx.pid;", f"error_log {run_dir}/error.log warn;"] if run_dir else []
    listen_line = f"listen {listen};"
    if tls:
        listen_line = f"listen {listen} ssl;\n    ssl_certificate {tls[0]};\n    ssl_certificate_key {tls[1]};"
    if worker_user:
        head.append(f"user {worker_user};")
    return "\n".join(head) + f"""
worker_processes 1;
events {{ worker_connections 4096; }}
http {{
  access_log off;
  types {{ text/html html; text/css css; application/javascript js mjs; application/json json map;
          image/png png; image/svg+xml svg; font/woff2 woff2; font/woff woff; font/ttf ttf; }}
  default_type application/octet-stream;
{paths}
  map $http_upgrade $connection_upgrade {{ default upgrade; '' close; }}
  upstream sph1d {{
    least_conn;
{servers}
  }}
  # all that is not a page: /liveness, the static files the apps serve
  upstream sph1d_other {{
{servers}
  }}
  # a websocket goes to the backend named by the cookie of its page; all else to the pool
  map "$http_upgrade:$cookie_{COOKIE}" $sph1d_backend {{
    default sph1d;
{sticky}
  }}
  # a class's page goes to the process that holds the class: its code's first character
  # (app.serving.replicas; replica k of N started with SPH1D_REPLICA=k/N)
  map $arg_class $sph1d_class {{
    default "";
{classes}
  }}
  map $sph1d_class $sph1d_target {{
    "" $sph1d_backend;
    default $sph1d_class;
  }}
  server {{
    {listen_line}
{statics}
    location / {{
      proxy_pass http://$sph1d_target;
{proxy}
      add_header Set-Cookie "{COOKIE}=$upstream_addr; Path=/; HttpOnly; SameSite=Lax";
      error_page 502 504 = @pool;
    }}
    # the cookie's backend is gone (restarted, removed): any live one
    location @pool {{
      proxy_pass http://sph1d;
{proxy}
      add_header Set-Cookie "{COOKIE}=$upstream_addr; Path=/; HttpOnly; SameSite=Lax";
    }}
  }}
}}
"""


def public_origins(address, port):
    """The websocket origins a server on ``address:port`` accepts unless told others:
    its own address only (a page from any other site is refused: 403)."""
    return [f"{address}:{port}"]


def nginx_binary():
    return shutil.which("nginx") or next((p for p in ("/usr/sbin/nginx",) if os.path.exists(p)), None)


class Cluster:
    """N explorer processes and the nginx in front of them, on this machine."""

    def __init__(self, backends, nginx, run_dir, port):
        self.backends, self.nginx, self.run_dir, self.port = backends, nginx, run_dir, port
        self.url = f"http://localhost:{port}"

    def backend_urls(self):
        return [f"http://127.0.0.1:{p.port}" for p in self.backends]

    def stop(self):
        if self.nginx is not None and self.nginx.poll() is None:
            self.nginx.send_signal(signal.SIGQUIT)  # graceful: finish the requests in flight
            try:
                self.nginx.wait(10)
            except subprocess.TimeoutExpired:
                self.nginx.kill()
                self.nginx.wait(10)
        for proc in self.backends:
            stop_server(proc)
        shutil.rmtree(self.run_dir, ignore_errors=True)


def start_cluster(port, procs=None, address="127.0.0.1", origins=None, cpus=None, timeout=180):
    """Start ``procs`` explorer processes (default: one per core) and nginx on ``address:port``;
    returns the Cluster once nginx answers /liveness. ``cpus``: as start_server's."""
    nginx = nginx_binary()
    if nginx is None:
        raise RuntimeError("nginx is not installed: run 'sudo apt-get install nginx' (Debian/Ubuntu)")
    procs = procs or len(os.sched_getaffinity(0))
    origins = origins or [f"localhost:{port}", f"127.0.0.1:{port}"]
    ports = [free_port() for _ in range(procs)]
    started = []
    # the pages kept ready (app.serving.pool): a lecture hall's in all, unless the caller set a size
    pages = {} if "SPH1D_PAGE_POOL" in os.environ else {"SPH1D_PAGE_POOL": str(pool.pages_per_process(procs))}
    try:
        # all at once: each warms its kernels and stored runs (~10 s), in parallel
        for k, p in enumerate(ports):
            started.append(start_server(p, cpus=cpus, origins=origins, wait=False,
                                        env={**pages, "SPH1D_REPLICA": f"{k}/{procs}"}))
        for proc in started:
            proc.wait_ready(timeout)
    except Exception:
        for proc in started:
            stop_server(proc)
        raise
    run_dir = tempfile.mkdtemp(prefix="sph1d-nginx-")
    os.chmod(run_dir, 0o755)  # the workers (another user when we are root) read through it
    conf = Path(run_dir) / "nginx.conf"
    user = "nobody nogroup" if os.geteuid() == 0 else None
    conf.write_text(nginx_config([f"127.0.0.1:{p}" for p in ports], f"{address}:{port}", run_dir,
                                 worker_user=user, gzipped=precompress(run_dir)))
    proxy = subprocess.Popen([nginx, "-p", run_dir, "-c", str(conf), "-g", "daemon off;"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    cluster = Cluster(started, proxy, run_dir, port)
    if await_liveness(port, proxy, 20):
        return cluster
    why = f"nginx exited: {proxy.stderr.read().decode(errors='replace').strip()}" if proxy.poll() is not None \
        else f"nginx did not answer on port {port} within 20 s"
    cluster.stop()
    raise RuntimeError(why)


def wait_ready_for_class(cluster, timeout=600.0):
    """Wait until every process's page pool is full (app.serving.pool): the server can take
    a class arriving in the same minute. Returns the pages ready."""
    states = [wait_pool_full(proc, timeout) for proc in cluster.backends]
    return sum(s[0] for s in states if s)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m app.serving.cluster", description=__doc__.splitlines()[0])
    parser.add_argument("--port", type=int, default=5006)
    parser.add_argument("--address", default="localhost")
    parser.add_argument("--procs", type=int, default=0, help="explorer processes (default: one per core)")
    parser.add_argument("--origin", action="append", default=[],
                        help="public host:port browsers use, if not address:port (repeatable)")
    parser.add_argument("--nginx-config", action="store_true",
                        help="print an nginx.conf for --backend addresses and exit (see deploy/)")
    parser.add_argument("--backend", action="append", default=[], help="host:port of a replica (--nginx-config)")
    parser.add_argument("--listen", default="80", help="what the printed config listens on (--nginx-config)")
    parser.add_argument("--tls", nargs=2, metavar=("CERT", "KEY"), help="end TLS in nginx (--nginx-config)")
    args = parser.parse_args(argv)
    if args.nginx_config:
        if not args.backend:
            parser.error("--nginx-config needs at least one --backend host:port")
        argv_text = " ".join(sys.argv[1:] if argv is None else argv)
        print(nginx_config(args.backend, args.listen, static=False, tls=args.tls,
                           comment=f"generated by: python -m app.serving.cluster {argv_text}"))
        return 0
    origins = args.origin or public_origins(args.address, args.port)
    if nginx_binary() is None:
        print("nginx not found (sudo apt-get install nginx): serving with one process", file=sys.stderr)
        return subprocess.call([sys.executable, "-m", "panel", "serve", *serve_args(origins),
                                "--address", args.address, "--port", str(args.port)],
                               env={**os.environ, "PYTHONMALLOC": os.environ.get("PYTHONMALLOC", "malloc")})
    procs = args.procs or len(os.sched_getaffinity(0))
    print(f"starting {procs} explorer processes (each warms up, ~10 s) and nginx ...", flush=True)
    t0 = time.perf_counter()
    cluster = start_cluster(args.port, procs, address=args.address, origins=origins)
    url = f"http://{args.address}:{args.port}/explorer"
    print(f"sph1d explorer: {url}  ({procs} processes behind nginx; Ctrl-C stops)", flush=True)
    print("  it serves now; its pages for a class are being built ahead ...", flush=True)
    ready = wait_ready_for_class(cluster)
    print(f"ready for a class: {ready} pages built ahead, {time.perf_counter() - t0:.0f} s after the start",
          flush=True)
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    try:
        while not stop and cluster.nginx.poll() is None and all(p.poll() is None for p in cluster.backends):
            time.sleep(0.5)
    except KeyboardInterrupt:
        pass
    finally:
        cluster.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
