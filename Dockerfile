# The reproduction in a container: Debian 12, the same install script and make targets as CI.
#   docker build -t platoon .
#   docker run --rm -v "$PWD/results:/results" platoon
# runs `make sweep SWEEP=paper_table1` and leaves results/paper_table1/ (table, summary, Table I
# comparison, figures) in the mounted folder. Another sweep: append `make sweep SWEEP=paper_fig5-13`.
# The Table I comparison reads sweeps/reference/paper_table1.json (a copy of ../shared/reference).
FROM debian:12

ENV DEBIAN_FRONTEND=noninteractive LANG=C.UTF-8
WORKDIR /work/main
COPY scripts/install_deps.sh scripts/install_deps.sh
RUN bash scripts/install_deps.sh && rm -rf /var/lib/apt/lists/*

COPY . .
RUN make build BUILD=build \
    && rm -rf results && mkdir -p /results && ln -s /results results

VOLUME ["/results"]
CMD ["make", "sweep", "SWEEP=paper_table1"]
