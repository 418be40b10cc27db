# sph1d on several containers: two explorer replicas behind nginx (least connections,
# websocket affinity by cookie: app/cluster.py). One replica per core or machine;
# to add one, add a service with the next address and SPH1D_REPLICA (k/N: its place,
# which names the classes it holds) and regenerate nginx.conf:
#   python -m app.serving.cluster --nginx-config --backend 172.28.0.11:5006 --backend 172.28.0.12:5006 \
#       --listen 80 > deploy/nginx.conf
# Run from the repository's top folder:
#   docker compose -f deploy/compose.yaml up --build
# then browse http://localhost:8080/explorer (SPH1D_ORIGIN: the host:port visitors use).
# Behind TLS: end it in this nginx (--listen 443 --tls CERT KEY, mount the files) or in a
# load balancer in front; the replicas run with --use-xheaders (SPH1D_SERVE_FLAGS) so they
# see the visitor's scheme and address, and SPH1D_ORIGIN is the public https host.
x-replica: &replica
  build: ..
  image: sph1d
  restart: unless-stopped
  environment:
    SPH1D_ORIGIN: "${SPH1D_ORIGIN:-localhost:8080}"
    SPH1D_SERVE_FLAGS: "--use-xheaders"
  healthcheck:  # the image's own check: /liveness answers 200
    test: ["CMD", "python", "-c", "import urllib.request,sys; sys.exit(0 if urllib.request.urlopen('http://127.0.0.1:5006/liveness', timeout=4).status == 200 else 1)"]
    interval: 15s
    timeout: 5s
    start_period: 60s
    retries: 3

services:
  app1:
    <<: *replica
    environment:  # (the anchor's, and its place: a class's pages come to the replica of its code)
      SPH1D_ORIGIN: "${SPH1D_ORIGIN:-localhost:8080}"
      SPH1D_SERVE_FLAGS: "--use-xheaders"
      SPH1D_REPLICA: "0/2"
    networks:
      sph1d:
        ipv4_address: 172.28.0.11
  app2:
    <<: *replica
    environment:  # (the anchor's, and its place: a class's pages come to the replica of its code)
      SPH1D_ORIGIN: "${SPH1D_ORIGIN:-localhost:8080}"
      SPH1D_SERVE_FLAGS: "--use-xheaders"
      SPH1D_REPLICA: "1/2"
    networks:
      sph1d:
        ipv4_address: 172.28.0.12
  proxy:
    image: nginx:1.27-alpine
    restart: unless-stopped
    ports:
      - "8080:80"
    volumes:
      - ./nginx.conf:/etc/nginx/nginx.conf:ro
    depends_on:
      app1: {condition: service_healthy}
      app2: {condition: service_healthy}
    networks:
      sph1d:
        ipv4_address: 172.28.0.2

networks:
  sph1d:
    ipam:
      config:
        - subnet: 172.28.0.0/24
