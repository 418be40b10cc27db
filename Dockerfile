# sph1d explorer: panel serve on 0.0.0.0:5006.
#   docker build -t sph1d .
#   docker run -p 5006:5006 -e SPH1D_ORIGIN=my.host.example:5006 sph1d
# One process per container: for every core or machine, more replicas behind nginx
# (deploy/compose.yaml). SPH1D_SERVE_FLAGS: more `panel serve` options (behind a
# TLS proxy: --use-xheaders).
FROM python:3.12-slim

ENV PYTHONDONTWRITEBYTECODE=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    NUMBA_CACHE_DIR=/var/cache/sph1d-numba \
    SPH1D_ORIGIN=localhost:5006 \
    SPH1D_SERVE_FLAGS="" \
    PYTHONMALLOC=malloc

RUN useradd --create-home --uid 10001 sph1d
WORKDIR /opt/sph1d
COPY pyproject.toml README.md ./
COPY solver ./solver
COPY app ./app
COPY figures ./figures
COPY studies ./studies
COPY scripts/image-setup.sh ./scripts/
RUN sh scripts/image-setup.sh python "$NUMBA_CACHE_DIR" && chown -R sph1d "$NUMBA_CACHE_DIR"

USER sph1d
EXPOSE 5006
HEALTHCHECK --interval=30s --timeout=5s --start-period=30s \
    CMD python -c "import urllib.request,sys; sys.exit(0 if urllib.request.urlopen('http://127.0.0.1:5006/liveness', timeout=4).status == 200 else 1)"
CMD ["sh", "-c", "exec panel serve app/explorer.py --address 0.0.0.0 --port 5006 --allow-websocket-origin \"$SPH1D_ORIGIN\" --liveness --warm --num-procs 1 --check-unused-sessions 1000 --unused-session-lifetime 15000 $SPH1D_SERVE_FLAGS"]
