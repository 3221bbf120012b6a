# platoon in a container: Debian 12, two stages.
#   builder  the toolchain (scripts/install_deps.sh); builds platoon and every test suite with the
#            README's make targets, runs the tests but the `faults` label (a failing test fails
#            the build; --build-arg TESTS=all|none, below),
#            and collects the binary, the packages its libraries come from and two package lists
#   runtime  debian:12 with those libraries, matplotlib and pandas, platoon as `cmake --install`
#            lays it out (/usr/local/bin/platoon, its figure and page scripts in
#            /usr/local/share/platoon/scripts/, where the binary finds them, and the Python
#            package in /usr/local/lib/python3.X/dist-packages/platoon/, where /usr/bin/python3
#            imports it: `docker run --entrypoint python3 platoon -c "import platoon"`) and the
#            sweeps; no compiler, no build folder, no apt lists; runs as any user
#
#   docker build -t platoon .                     (podman build -t platoon . works the same)
#   mkdir -p results
#   docker run --rm --user "$(id -u):$(id -g)" -v "$PWD/results:/results" platoon
#   docker run --rm --user "$(id -u):$(id -g)" -v "$PWD/results:/results" platoon sweep sweeps/paper_fig5-13.json
#
# The entry point is platoon itself: the arguments are a platoon command line, run in
# /opt/platoon, where sweeps/ is and results/ is a link to the /results mount.
# The default command is `platoon sweep sweeps/paper_table1.json`. Results belong to the user the
# container runs as (--user; 1000:1000 when none is given), who needs no entry in /etc/passwd.
#
# The build context must include .git, and every tracked file as committed: the version stamp
# (cmake/GitVersion.cmake, `git rev-parse HEAD`) becomes <commit>-dirty when a tracked file
# differs or is missing, and every result records it. So .dockerignore leaves out untracked
# things only, and nothing here deletes files of the checkout (results/published/ stays).
#
# Versions: the base is whatever `debian:12` is where the image is built (scripts/ci_container.sh
# makes it from the Debian mirror apt uses, with debootstrap, and records the mirror's date); the
# packages are those of that mirror on that day. The image keeps the lists of both stages
# (/usr/local/share/platoon/packages-{builder,runtime}.txt, `Package Version` per line), which
# ci_container.sh prints. To pin the base, build with --build-arg BASE=debian@sha256:<digest>.
ARG BASE=debian:12

FROM ${BASE} AS builder
LABEL platoon.stage=builder
ENV DEBIAN_FRONTEND=noninteractive LANG=C.UTF-8
# The packages first, from the install script alone: a change to the sources reuses this layer.
# No Open MPI (the container binary is built without MPI, below), so no gfortran either.
COPY scripts/install_deps.sh /tmp/install_deps.sh
RUN bash /tmp/install_deps.sh \
    && rm -rf /var/lib/apt/lists/* /var/cache/apt/archives/*.deb \
    && mkdir -p /out/bin /out/share/platoon \
    && dpkg-query -W -f='${Package} ${Version}\n' | sort >/out/share/platoon/packages-builder.txt

WORKDIR /src
COPY . .
# -DPLATOON_MPI=OFF: one container is one process (OpenMP on its cores); MPI across machines uses
# the site's MPI and launcher (docs/CLUSTER.md), not a copy inside an image, and the runtime stays
# free of Open MPI. `--shard` and `platoon merge` work without MPI.
# TESTS: empty (the default) builds every suite and runs every unit, regression and sweep test but
# the `faults` label (real signals, kill -9, full disks, timing-bound and serial: CI's `test`
# stage runs them on the same commit, outside the container); `all` runs those too, as `make test`
# does; `none` builds the binary alone (`make platoon`) and runs nothing: CI uses it, since its
# `test` stage has just built and run every suite on the same commit, and the suites' build is
# a third of the image's build time (CI's 90 minutes).
ARG JOBS=
ARG TESTS=
RUN if [ -n "$(git status --porcelain --untracked-files=no)" ]; then \
      echo "Dockerfile: tracked files differ from the commit; the version stamp will say -dirty:"; \
      git status --short --untracked-files=no; \
    fi \
    && case "$TESTS" in ""|all) target=build ;; none) target="platoon python" ;; \
         *) echo "Dockerfile: TESTS must be empty, all or none, not '$TESTS'"; exit 2 ;; esac \
    && make $target BUILD=/build DEPS_FLAGS= CMAKE_FLAGS=-DPLATOON_MPI=OFF JOBS="${JOBS:-$(nproc)}" \
    && /build/platoon --version
RUN case "$TESTS" in none) exit 0 ;; all) exclude= ;; *) exclude="-LE faults" ;; esac \
    && ctest --test-dir /build --output-on-failure -j"${JOBS:-$(nproc)}" $exclude
# The binary, its scripts and the Python package (cmake --install: bin/, share/platoon/scripts/,
# lib/python3.X/dist-packages/platoon/, which /usr/local/ is for /usr/bin/python3), and the
# Debian packages the shared libraries of both come from (the runtime installs them).
RUN cmake --install /build --prefix /out \
    && for lib in $( (ldd /build/platoon; ldd /build/python/platoon/_platoon*.so) \
                     | awk '$2 == "=>" && $3 ~ /^\// { print $3 }' | sort -u); do \
         real=$(readlink -f "$lib"); \
         pkg=$(dpkg -S "$lib" 2>/dev/null || dpkg -S "$real" 2>/dev/null \
               || dpkg -S "/lib${real#/usr/lib}" 2>/dev/null) \
           || { echo "Dockerfile: no package ships $lib"; exit 1; }; \
         echo "${pkg%%:*}"; \
       done | sort -u >/out/share/platoon/runtime-libraries.txt \
    && cat /out/share/platoon/runtime-libraries.txt

FROM ${BASE} AS runtime
ENV DEBIAN_FRONTEND=noninteractive LANG=C.UTF-8
# No documentation, manual pages or translations in this stage (as Debian's slim images do;
# copyright files stay).
RUN printf '%s\n' 'path-exclude /usr/share/doc/*' 'path-include /usr/share/doc/*/copyright' \
      'path-exclude /usr/share/man/*' 'path-exclude /usr/share/info/*' 'path-exclude /usr/share/locale/*' \
      >/etc/dpkg/dpkg.cfg.d/platoon-slim
# matplotlib for the figures, pandas for the Python package's frames and the libraries platoon
# links, in a layer that source changes reuse.
# python3-munkres satisfies python3-fonttools' "python3-scipy | python3-munkres": without it apt
# takes scipy, whose pythran brings g++, Boost and the Python headers (the image was 1.27 GB).
RUN apt-get update -qq \
    && apt-get install -y -qq --no-install-recommends python3-matplotlib python3-munkres \
         python3-pandas libgomp1 libfmt9 libspdlog1.10 \
    && rm -rf /var/lib/apt/lists/* /var/cache/apt/archives/*.deb
COPY --from=builder /out/ /usr/local/
# Should the binary link more than the line above installs, the builder's list adds it here.
RUN missing=""; \
    for p in $(cat /usr/local/share/platoon/runtime-libraries.txt); do \
      dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing="$missing $p"; \
    done; \
    if [ -n "$missing" ]; then \
      echo "Dockerfile: installing$missing for platoon"; \
      apt-get update -qq && apt-get install -y -qq --no-install-recommends $missing \
      && rm -rf /var/lib/apt/lists/* /var/cache/apt/archives/*.deb; \
    fi \
    && if ldd /usr/local/bin/platoon | grep 'not found'; then exit 1; fi \
    && python3 -c "import platoon; print('platoon', platoon.__version__, 'for Python')" \
    && dpkg-query -W -f='${Package} ${Version}\n' | sort >/usr/local/share/platoon/packages-runtime.txt
COPY --from=builder /src/sweeps/ /opt/platoon/sweeps/
# /results is open to every user (1777), so any --user can write there when nothing is mounted;
# a bind mount brings the host folder's own owner and mode (it must be writable by that user).
# HOME and matplotlib's cache go to /tmp, writable by anyone.
RUN mkdir -m 1777 /results && ln -s /results /opt/platoon/results
ENV HOME=/tmp MPLCONFIGDIR=/tmp/matplotlib
WORKDIR /opt/platoon
VOLUME ["/results"]
USER 1000:1000
ENTRYPOINT ["platoon"]
CMD ["sweep", "sweeps/paper_table1.json"]
