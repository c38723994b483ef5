# hk_apt.sh - sourced by every install step of the two README commands (tools/deps.sh,
# tools/pyenv.sh, tools/fetch-cmocka.sh, tools/sysroot-arm64.sh and the tests' own helpers).
# Installs Debian packages without ever writing the machine's apt configuration (/etc/apt):
#   hk_apt_init STEP          the step's name for every message; sudo when not root; the sbin
#                             folders appended to PATH (Debian's user PATH has none: depmod, tc);
#                             removes the deb-src file that earlier hilkit versions wrote
#   hk_apt_missing PKG...     prints the packages that are not installed
#   hk_apt_install PKG...     installs the missing ones (apt-get update first when one has no
#                             candidate yet); on failure prints what failed and the fix, returns 1
#   hk_apt_private DIR KIND [debian-only]
#                             a private apt state in DIR (own lists, cache, sources, no locking)
#                             on the machine's own Debian/Ubuntu mirrors and keyrings, KIND deb
#                             or deb-src; fills the array HK_APT_OPTS for apt-get/apt-cache
#   hk_fail WHAT FIX          prints "STEP: WHAT" and "  fix: FIX" on stderr, returns 1
# Nothing here downloads anything apt does not verify: no --allow-unauthenticated, no
# [trusted=yes]; apt checks each Release file's signature and every file's hash against it.

hk_apt_step=install
hk_sudo=()

hk_fail() {
  echo "$hk_apt_step: $1" >&2
  echo "  fix: $2" >&2
  return 1
}

# The sbin folders on PATH, where a normal user's PATH lacks them (Debian: /usr/local/bin:/usr/bin:
# /bin:/usr/games); system tools keep their names and are found there.
hk_sbin_path() {
  local d
  for d in /usr/local/sbin /usr/sbin /sbin; do
    case ":$PATH:" in *":$d:"*) ;; *) [ -d "$d" ] && PATH=$PATH:$d ;; esac
  done
  export PATH
}

# The exact file tools/fetch-cmocka.sh wrote before it kept its apt state private: four lines,
# Types: deb-src, one URI, one suite, Components: main. Another file of that name is left alone.
hk_apt_old_desrc=/etc/apt/sources.list.d/hilkit-deb-src.sources
hk_apt_is_old_desrc() {
  [ -f "$1" ] && [ "$(wc -l <"$1")" -eq 4 ] &&
    awk 'NR == 1 && $0 != "Types: deb-src" { exit 1 }
         NR == 2 && $0 !~ /^URIs: [^ ]+$/ { exit 1 }
         NR == 3 && $0 !~ /^Suites: [^ ]+$/ { exit 1 }
         NR == 4 && $0 != "Components: main" { exit 1 }' "$1"
}
hk_apt_repair() {
  hk_apt_is_old_desrc "$hk_apt_old_desrc" || return 0
  if "${hk_sudo[@]}" rm -f "$hk_apt_old_desrc"; then
    echo "$hk_apt_step: removed $hk_apt_old_desrc, written by an earlier hilkit (it broke apt-get update where debian.sources has Signed-By)" >&2
  else
    hk_fail "cannot remove $hk_apt_old_desrc (written by an earlier hilkit)" "sudo rm $hk_apt_old_desrc"
  fi
}

hk_apt_init() {
  hk_apt_step=$1
  hk_sbin_path
  hk_sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    hk_sudo=(sudo)
    command -v sudo >/dev/null || hk_sudo=(hk_no_sudo)
  fi
  hk_apt_repair || true
}
hk_no_sudo() {
  hk_fail "needs root for '$*' and sudo is not installed" "run this step as root once, or install sudo (apt-get install sudo, as root), then rerun"
}

hk_apt_missing() {
  local p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || echo "$p"
  done
}

# packages among $@ that apt knows no candidate for
hk_apt_nocandidate() {
  local p c
  for p in "$@"; do
    c=$(apt-cache policy "$p" 2>/dev/null | sed -n 's/^ *Candidate: *//p')
    [ -n "$c" ] && [ "$c" != "(none)" ] || echo "$p"
  done
}

hk_apt_install() {
  local missing out nc
  mapfile -t missing < <(hk_apt_missing "$@")
  [ ${#missing[@]} -eq 0 ] && return 0
  command -v apt-get >/dev/null ||
    { hk_fail "needs ${missing[*]} and this machine has no apt-get" "install ${missing[*]} (or their equivalents) with the system's package manager, then rerun"; return 1; }
  echo "$hk_apt_step: installing ${missing[*]}" >&2
  out=$(mktemp)
  if [ -n "$(hk_apt_nocandidate "${missing[@]}")" ] || ! hk_apt_get install "${missing[@]}" >"$out" 2>&1; then
    local ufail=0
    { hk_apt_get update >"$out" 2>&1 && ! hk_apt_fetch_failed "$out"; } || ufail=1
    nc=$(hk_apt_nocandidate "${missing[@]}" | paste -sd' ' -)
    if [ -n "$nc" ] && [ $ufail = 1 ]; then
      grep -E '^(E|W|Err):' "$out" | head -n 8 >&2
      rm -f "$out"
      hk_fail "apt-get update could not fetch the package lists (no network, or a mirror down?), so $nc cannot be installed" \
        "make 'sudo apt-get update' succeed (network, proxy, the mirrors in /etc/apt/sources.list*), then rerun"
      return 1
    fi
    if [ -n "$nc" ]; then
      rm -f "$out"
      hk_fail "no package $nc in this machine's apt sources" \
        "enable the distribution's main component (Debian 12 bookworm main has every package hilkit uses), run 'sudo apt-get update', then rerun"
      return 1
    fi
    if [ $ufail = 1 ]; then
      grep -E '^(E|W|Err):' "$out" | head -n 4 >&2
      echo "$hk_apt_step: some package lists could not be fetched (above); installing from the ones apt has" >&2
    fi
    if ! hk_apt_get install "${missing[@]}" >"$out" 2>&1; then
      grep -E '^(E|W|Err):' "$out" | head -n 8 >&2
      rm -f "$out"
      hk_fail "apt-get install ${missing[*]} failed" \
        "see apt's message above: a download that failed needs the network or the mirror back; an interrupted dpkg needs 'sudo dpkg --configure -a'; then rerun"
      return 1
    fi
  fi
  rm -f "$out"
}

# apt-get update exits 0 when an index could not be fetched (it only warns): its log tells
hk_apt_fetch_failed() { grep -qE '^(Err:|[WE]: (Failed to fetch|Some index files failed))' "$1"; }

hk_apt_get() {
  "${hk_sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get -q -y -o Dpkg::Use-Pty=0 \
    $([ "$1" = install ] && echo --no-install-recommends) "$@"
}

# The machine's Debian and Ubuntu archive sources (one-line and deb822), one line each:
#   URI SUITE SIGNED-BY COMPONENT...
# SIGNED-BY is the entry's keyring file, or "-" (apt's trusted.gpg.d then). Entries of other
# repositories (third-party ones) are left out: they need not serve what hilkit fetches.
hk_apt_sources() {
  local f re='^[a-z+]+://[^ ]*/(debian(-security)?|ubuntu(-ports)?)/?$'
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] || continue
    awk -v re="$re" '$1 == "deb" { i = 2; sb = "-"
        if ($2 ~ /^\[/) { while (1) { if ($i ~ /signed-by=/) { sb = $i; sub(/.*signed-by=/, "", sb); sub(/\]$/, "", sb) }
                                      if ($i ~ /\]$/) break; i++ } i++ }
        if ($i !~ re) next
        line = $i " " $(i + 1) " " sb
        for (k = i + 2; k <= NF && $k !~ /^#/; k++) line = line " " $k
        print line }' "$f"
  done
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    awk -v re="$re" 'BEGIN { RS = ""; FS = "\n" }
      { types = uris = suites = comps = ""; sb = "-"
        for (k = 1; k <= NF; k++) {
          if ($k ~ /^Types:/) types = $k; else if ($k ~ /^URIs:/) uris = $k
          else if ($k ~ /^Suites:/) suites = $k; else if ($k ~ /^Components:/) comps = $k
          else if ($k ~ /^Signed-By: *\//) { sb = $k; sub(/^Signed-By: */, "", sb); sub(/ .*/, "", sb) }
          else if ($k ~ /^Enabled: *no/) types = "" }
        if (types !~ /[ :]deb( |$)/) next
        sub(/^Components: */, "", comps)
        nu = split(uris, u, " "); ns = split(suites, s, " ")
        for (a = 2; a <= nu; a++) if (u[a] ~ re) for (b = 2; b <= ns; b++) print u[a], s[b], sb, comps }' "$f"
  done
}

# hk_apt_private DIR KIND [debian-only]: see the top of this file.
hk_apt_private() {
  local dir=$1 kind=$2 only=${3:-} uri suite sb comps opt
  mkdir -p "$dir/lists/partial" "$dir/cache/archives/partial" "$dir/parts" "$dir/prefs"
  : >"$dir/status.empty"
  hk_apt_sources | sort -u | while read -r uri suite sb comps; do
    case $only:$uri in debian-only:*ubuntu*) continue ;; esac
    opt=""
    [ "$sb" != - ] && [ -r "$sb" ] && opt=" [signed-by=$sb]"
    echo "$kind$opt $uri $suite ${comps:-main}"
  done >"$dir/sources.list"
  HK_APT_OPTS=(-q -o Dir::State::Lists="$dir/lists" -o Dir::Cache="$dir/cache"
    -o Dir::State::status="$dir/status.empty"
    -o Dir::Etc::SourceList="$dir/sources.list" -o Dir::Etc::SourceParts="$dir/parts"
    -o Dir::Etc::Preferences="$dir/prefs/none" -o Dir::Etc::PreferencesParts="$dir/prefs"
    -o Debug::NoLocking=1 -o Acquire::Languages=none -o Acquire::AllowInsecureRepositories=false
    -o Acquire::IndexTargets::deb::DEP-11::DefaultEnabled=false
    -o Acquire::IndexTargets::deb::DEP-11-icons::DefaultEnabled=false
    -o Acquire::IndexTargets::deb::DEP-11-icons-small::DefaultEnabled=false
    -o Acquire::IndexTargets::deb::Contents-deb::DefaultEnabled=false)
  # as root apt drops to the _apt user for downloads, which cannot write a private folder
  [ "$(id -u)" -eq 0 ] && HK_APT_OPTS+=(-o APT::Sandbox::User=root)
  [ -s "$dir/sources.list" ]
}
