#!/usr/bin/env bash
# CI (issue 10): the container, built and run for real, with neither a Docker daemon nor a registry.
#  1. base: a debian:12 (bookworm) made with debootstrap --variant=minbase from the Debian mirror
#     apt uses on this machine, imported with `podman import` as docker.io/library/debian:12, so
#     the Dockerfile's FROM resolves to it (podman build --pull=never);
#  2. image: `podman build` of the Dockerfile (the builder stage builds and runs every test); the
#     steps' durations and the image's size are printed, and the runtime stage's package list;
#  3. run: the version stamp must be this checkout's commit; then the default command
#     (paper_table1) as a user and group that exist nowhere in the image, and
#     `sweep sweeps/paper_fig5-13.json` as the image's default user, each into a bind-mounted
#     folder: every file there must belong to that user, figures must be drawn, and every file of
#     results/published/<sweep>/ (the table, the comparison) must be byte-identical to the
#     container's.
# Any difference fails the script (exit 1). Run as root (rootful podman), from any folder.
#
# Podman on this kind of machine (Debian 12 VM, hybrid cgroups, no systemd): crun fails, so runc
# with the cgroupfs manager; the default ulimits are above what the machine allows, so nofile
# 20000 and nproc 32768. Both are in a containers.conf of our own (CONTAINERS_CONF) and repeated
# as flags.
#
# Environment:
#   IMAGE          tag to build (platoon:ci). The base is tagged docker.io/library/debian:12,
#                  replacing any image of that name in this machine's podman storage.
#   BASE_TAR       a tarball of the base: imported when it exists, else written after debootstrap
#                  (saves ~5 min between local runs; CI leaves it unset and starts from nothing)
#   MIRROR         the Debian mirror (default: the one apt uses here for bookworm)
#   RUN_USER       uid:gid for the run (4321:4321)
#   BUILD_TIMEOUT  seconds for `podman build` (4500: about 30 min are needed on 2 idle cores, and
#                  53 were on the shared 2-core VM at load 11 to 15)
#   KEEP=0         remove the image, the base and the build cache at the end
set -euo pipefail
cd "$(dirname "$0")/.."
IMAGE=${IMAGE:-platoon:ci}
RUN_USER=${RUN_USER:-4321:4321}
BUILD_TIMEOUT=${BUILD_TIMEOUT:-4500}
KEEP=${KEEP:-1}
suite=bookworm

if [ "$(id -u)" -ne 0 ]; then
  echo "ci_container.sh: run as root (debootstrap and rootful podman)" >&2
  exit 2
fi
bash scripts/install_deps.sh --with-container

work=$(mktemp -d "${TMPDIR:-/var/tmp}/platoon-ci-container.XXXXXX")
cleanup() {
  if [ "$KEEP" = 0 ]; then
    podman rmi -f "$IMAGE" docker.io/library/debian:12 >/dev/null 2>&1 || true
    podman image prune -f --filter label=platoon.stage=builder >/dev/null 2>&1 || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT

cat >"$work/containers.conf" <<'EOF'
[containers]
default_ulimits = ["nofile=20000:20000", "nproc=32768:32768"]
[engine]
runtime = "runc"
cgroup_manager = "cgroupfs"
events_logger = "file"
EOF
export CONTAINERS_CONF="$work/containers.conf"
podman=(podman --runtime runc --cgroup-manager cgroupfs)
ulimits=(--ulimit nofile=20000:20000 --ulimit nproc=32768:32768)

# The mirrors apt uses here: the first URI serving $suite, and the one serving $suite-security.
read -r apt_mirror security_mirror < <(python3 - "$suite" <<'EOF'
import glob, re, sys
suite = sys.argv[1]
entries = []  # (uri, [suites])
for path in ["/etc/apt/sources.list"] + sorted(glob.glob("/etc/apt/sources.list.d/*.list")):
    try:
        lines = open(path).read().splitlines()
    except OSError:
        continue
    for line in lines:
        words = re.sub(r"\[[^]]*\]", "", line.split("#")[0]).split()
        if len(words) >= 3 and words[0] == "deb":
            entries.append((words[1], [words[2]]))
for path in sorted(glob.glob("/etc/apt/sources.list.d/*.sources")):
    for stanza in re.split(r"\n\s*\n", open(path).read()):
        fields = {}
        for line in stanza.splitlines():
            if line.startswith("#") or ":" not in line or line[0].isspace():
                continue
            key, value = line.split(":", 1)
            fields[key.strip().lower()] = value.split()
        if "deb" in fields.get("types", []) and fields.get("enabled", ["yes"])[0] != "no":
            for uri in fields.get("uris", []):
                entries.append((uri, fields.get("suites", [])))
main = next((u for u, s in entries if suite in s), "")
security = next((u for u, s in entries if suite + "-security" in s), "")
print(main or "-", security or "-")
EOF
)
MIRROR=${MIRROR:-$apt_mirror}
if [ -z "$MIRROR" ] || [ "$MIRROR" = - ]; then
  echo "ci_container.sh: apt has no source for $suite; set MIRROR" >&2
  exit 2
fi

t0=$(date +%s)
# 1. The base image.
if [ -n "${BASE_TAR:-}" ] && [ -f "$BASE_TAR" ]; then
  echo "ci_container.sh: base from $BASE_TAR" >&2
  base_tar=$BASE_TAR
else
  echo "ci_container.sh: debootstrap --variant=minbase $suite from $MIRROR" >&2
  rootfs="$work/rootfs"
  debootstrap --variant=minbase "$suite" "$rootfs" "$MIRROR" >"$work/debootstrap.log" 2>&1 || {
    tail -40 "$work/debootstrap.log" >&2
    echo "ci_container.sh: debootstrap failed" >&2
    exit 1
  }
  release_date=$(sed -n 's/^Date: //p' "$rootfs"/var/lib/apt/lists/*_Release 2>/dev/null | head -1)
  # apt inside the image uses the same mirror as this machine, as the host's apt is configured.
  rm -f "$rootfs/etc/apt/sources.list"
  {
    printf 'Types: deb\nURIs: %s\nSuites: %s %s-updates\nComponents: main\n' "$MIRROR" "$suite" "$suite"
    printf 'Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg\n'
    if [ "$security_mirror" != - ]; then
      printf '\nTypes: deb\nURIs: %s\nSuites: %s-security\nComponents: main\n' "$security_mirror" "$suite"
      printf 'Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg\n'
    fi
  } >"$rootfs/etc/apt/sources.list.d/debian.sources"
  # A mirror that serves a dated snapshot has expired Release files; where this machine's apt is
  # told to accept them, so is the image's (without it, apt-get update fails in the build).
  if apt-config dump | grep -i '^Acquire::Check-Valid-Until "false"' >/dev/null; then  # no -q: pipefail
    echo 'Acquire::Check-Valid-Until "false";' >"$rootfs/etc/apt/apt.conf.d/99platoon-ci-mirror"
  fi
  rm -rf "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/cache/apt/archives/*.deb
  printf 'debootstrap --variant=minbase %s %s\nmirror Release date: %s\nbuilt: %s\n' \
    "$suite" "$MIRROR" "${release_date:-unknown}" "$(date -u +%FT%TZ)" >"$rootfs/etc/platoon-base"
  base_tar="$work/base.tar"
  tar -C "$rootfs" --numeric-owner -cf "$base_tar" .
  rm -rf "$rootfs"
  if [ -n "${BASE_TAR:-}" ]; then cp "$base_tar" "$BASE_TAR"; fi
fi
"${podman[@]}" import --quiet --change 'CMD ["bash"]' "$base_tar" docker.io/library/debian:12 >/dev/null
t1=$(date +%s)
echo "ci_container.sh: base image in $((t1 - t0)) s:" >&2
"${podman[@]}" run --rm "${ulimits[@]}" docker.io/library/debian:12 cat /etc/platoon-base >&2 || true

# 2. The image.
echo "ci_container.sh: podman build -t $IMAGE (log: $work/build.log while it runs)" >&2
# Each line of the log starts with the time it came (seconds), for the steps' durations below.
stamp_lines() { while IFS= read -r line; do printf '%(%s)T %s\n' -1 "$line"; done; }
if ! timeout "$BUILD_TIMEOUT" "${podman[@]}" build --pull=never "${ulimits[@]}" -t "$IMAGE" \
     -f Dockerfile . 2>&1 | stamp_lines >"$work/build.log"; then
  tail -80 "$work/build.log" >&2
  echo "ci_container.sh: podman build failed (or ran past $BUILD_TIMEOUT s)" >&2
  exit 1
fi
t2=$(date +%s)
grep -E 'tests passed|Total Test time|[0-9] platoon [0-9]' "$work/build.log" | cut -d' ' -f2- >&2 || true
echo "ci_container.sh: the build's steps that took 10 s or more:" >&2
awk -v end="$t2" '
  function report(t) { if (t - start >= 10) printf "  %5d s  %s\n", t - start, substr(name, 1, 90) }
  / STEP [0-9]+\/[0-9]+: / { if (name != "") report($1); start = $1; name = $0; sub(/^[0-9]+ /, "", name) }
  END { if (name != "") report(end) }' "$work/build.log" >&2
size=$("${podman[@]}" image inspect --format '{{.Size}}' "$IMAGE")
echo "ci_container.sh: image $IMAGE built in $((t2 - t1)) s, $((size / 1000000)) MB" >&2
"${podman[@]}" images >&2

# 3. The runs: the version stamp, then two sweeps as two users.
status=0
expected=$(git rev-parse --short=12 HEAD)
[ -z "$(git status --porcelain --untracked-files=no)" ] || expected="$expected-dirty"
stamp=$("${podman[@]}" run --rm "${ulimits[@]}" --user "$RUN_USER" "$IMAGE" --version)
echo "ci_container.sh: $stamp" >&2
case "$stamp" in
  *"(git $expected,"*) ;;
  *) echo "ci_container.sh: the image says '$stamp', this checkout is $expected" >&2; status=1 ;;
esac
echo "ci_container.sh: runtime packages (Package Version):" >&2
"${podman[@]}" run --rm "${ulimits[@]}" --entrypoint cat "$IMAGE" /usr/local/share/platoon/packages-runtime.txt \
  | tr '\n' ' ' | fold -s -w 100 >&2
echo >&2

# check_run LABEL UID:GID SWEEP [ARGS...]: runs the image (ARGS as its command; none: its default
# command) as UID:GID (the image's default user when empty) into a fresh bind-mounted /results;
# every file there must belong to that user, figures must be drawn, and every file of
# results/published/SWEEP/ must be byte-identical to the run's.
check_run() {
  local label=$1 user=$2 sweep=$3 out="$work/results-$1" start f compared=0
  shift 3
  local as=()
  [ -n "$user" ] && as=(--user "$user")
  user=${user:-$("${podman[@]}" image inspect --format '{{.Config.User}}' "$IMAGE")}
  mkdir -p "$out"
  chown "$user" "$out"
  start=$(date +%s)
  if ! "${podman[@]}" run --rm "${ulimits[@]}" "${as[@]}" -v "$out:/results" "$IMAGE" "$@" \
       >"$work/run-$label.log" 2>&1; then
    cat "$work/run-$label.log" >&2
    echo "ci_container.sh: $label: the container's sweep failed" >&2
    status=1
    return
  fi
  run_times+=("$label $(($(date +%s) - start)) s")
  echo "ci_container.sh: $label ($sweep as ${user}): $(tail -1 "$work/run-$label.log")" >&2
  local strangers
  strangers=$(find "$out" \( ! -user "${user%%:*}" -o ! -group "${user##*:}" \) -printf '%u:%g %p\n')
  if [ -n "$strangers" ]; then
    echo "ci_container.sh: $label: files not owned by $user:" >&2
    echo "$strangers" | head -20 >&2
    status=1
  fi
  if ! compgen -G "$out/$sweep/figures/*.png" >/dev/null; then
    echo "ci_container.sh: $label: no figures drawn in the container" >&2
    status=1
  fi
  local published="results/published/$sweep"
  for f in "$published"/*; do
    [ -f "$f" ] || continue
    compared=$((compared + 1))
    if cmp "$f" "$out/$sweep/$(basename "$f")"; then
      echo "ci_container.sh: $label: $(basename "$f") identical to $f" >&2
    else
      echo "ci_container.sh: $label: $(basename "$f") DIFFERS from $f" >&2
      status=1
    fi
  done
  if [ "$compared" -eq 0 ] || [ ! -f "$published/table.csv" ]; then
    echo "ci_container.sh: $label: $published/table.csv is missing" >&2
    status=1
  fi
}
run_times=()
t3=$(date +%s)
check_run default "$RUN_USER" paper_table1  # the image's default command
# The README's second command, as the image's default user.
check_run fig5-13 "" paper_fig5-13 sweep sweeps/paper_fig5-13.json
t4=$(date +%s)
echo "ci_container.sh: base $((t1 - t0)) s, image build $((t2 - t1)) s, runs ${run_times[*]}," \
     "image $((size / 1000000)) MB, total $((t4 - t0)) s: $([ $status -eq 0 ] && echo ok || echo FAILED)"
exit $status
