#!/usr/bin/env python3
"""The fallback of .ci/fresh-debian.sh where no fresh Debian root can be made (not root, no mount).

Runs a clean build (no ccache, so the compiler really opens every header), the demo and a windowed view
under strace, maps every system file they open to its Debian package, and fails when a package lies
outside the dependency closure of tools/install-deps.sh's list plus what every Debian system has
(Essential and Priority: required). Weaker than a fresh system: it sees only files that exist here.

usage: dependency-check.py REPO [--target relume]   (--target limits the build, for a quicker look)
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

SYSTEM_PREFIXES = ("/usr/", "/lib", "/bin/", "/sbin/", "/opt/")
# Read when present, harmless when absent (locale data, time zones): not evidence of a dependency.
OPTIONAL_PREFIXES = ("/usr/share/locale/", "/usr/lib/locale/", "/usr/share/zoneinfo/", "/usr/share/i18n/")


def packages_listed(repo):
    script = open(os.path.join(repo, "tools", "install-deps.sh")).read()
    match = re.search(r'^packages="([^"]*)"', script, re.M)
    if not match:
        sys.exit("dependency-check: tools/install-deps.sh has no packages=\"...\" list")
    return match.group(1).split()


def base_system():
    out = subprocess.run(["dpkg-query", "-W", "-f", "${Package}\t${Essential}\t${Priority}\n"],
                         capture_output=True, text=True, check=True).stdout
    return [p for p, essential, priority in (line.split("\t") for line in out.splitlines())
            if essential == "yes" or priority == "required"]


def closure(roots):
    out = subprocess.run(["apt-cache", "depends", "--recurse", "--no-recommends", "--no-suggests",
                          "--no-conflicts", "--no-breaks", "--no-replaces", "--no-enhances"] + roots,
                         capture_output=True, text=True, check=True).stdout
    names = set()
    for line in out.splitlines():
        line = line.strip()
        if not line:
            continue
        key = line.split(":", 1)[0].lstrip("|")
        if ":" in line and key in ("Depends", "PreDepends"):
            line = line.split(":", 1)[1].strip()
        names.add(line.strip("<>").split(":")[0])
    return names


def traced(command, trace, cwd, env):
    print("dependency-check: tracing " + " ".join(command), file=sys.stderr)
    subprocess.run(["strace", "-f", "-qq", "-e", "trace=open,openat,execve", "-o", trace] + command,
                   cwd=cwd, env=env, check=True, stdout=subprocess.DEVNULL)


def opened_files(trace):
    files = set()
    # Interrupted calls (-f) print their result on a later line: take every path that exists.
    pattern = re.compile(r'(?:open|openat|execve)\((?:[A-Z_]+, )?"([^"]+)"')
    with open(trace) as f:
        for line in f:
            m = pattern.search(line)
            if (m and m.group(1).startswith(SYSTEM_PREFIXES) and not m.group(1).startswith(OPTIONAL_PREFIXES)
                    and os.path.isfile(m.group(1))):
                files.add(m.group(1))
    return files


def spellings(path):
    """The names dpkg may have recorded for a file: as opened, resolved, and before the /usr merge."""
    return list(dict.fromkeys([path, os.path.realpath(path), re.sub(r"^/usr/(lib|bin|sbin)", r"/\1", path)]))


def owners(files):
    """Package of each file, from one dpkg-query call; a file no package owns is missing from the result."""
    names = sorted({name for path in files for name in spellings(path)})
    owner_of_name = {}
    for chunk in (names[i:i + 2000] for i in range(0, len(names), 2000)):
        out = subprocess.run(["dpkg-query", "-S"] + chunk, capture_output=True, text=True).stdout
        for line in out.splitlines():
            packages, _, name = line.partition(": ")
            if name and "diversion" not in packages:
                owner_of_name[name.strip()] = packages.split(",")[0].split(":")[0].strip()
    owner = {}
    for path in files:
        for name in spellings(path):
            if name in owner_of_name:
                owner[path] = owner_of_name[name]
                break
    return owner


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    repo = os.path.abspath(sys.argv[1])
    target = sys.argv[sys.argv.index("--target") + 1] if "--target" in sys.argv else None
    for tool in ("strace", "dpkg-query", "apt-cache"):
        if not shutil.which(tool):
            sys.exit("dependency-check: needs " + tool + " (apt-get install strace)")

    allowed = closure(packages_listed(repo) + base_system())
    work = tempfile.mkdtemp(prefix="relume-depcheck-")
    env = dict(os.environ, CCACHE_DISABLE="1")
    env.pop("DISPLAY", None)
    build = os.path.join(work, "build")
    traces = []
    steps = [["cmake", "-S", repo, "-B", build, "-G", "Ninja"],
             ["cmake", "--build", build] + (["--target", target] if target else []),
             [os.path.join(build, "cli", "relume"), "demo", "--out", os.path.join(work, "out", "demo.png"),
              "--sequence", "1", "--no-window"]]
    if shutil.which("xvfb-run"):
        steps.append(["xvfb-run", "-a", os.path.join(build, "cli", "relume"), "view",
                      os.path.join(work, "out", "demo", "scene.json"), "--frames", "2"])
    files = set()
    try:
        for i, step in enumerate(steps):
            traces.append(os.path.join(work, "trace-%d.txt" % i))
            traced(step, traces[-1], work, env)
        for trace in traces:
            files |= opened_files(trace)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    owner = owners(files)
    outside = sorted((pkg, path) for path, pkg in owner.items() if pkg not in allowed)
    # A file no package owns (/usr/local, pip, a hand copy) cannot be installed by the script either.
    unowned = sorted(path for path in files if path not in owner)
    print("dependency-check: %d system files opened, %d in packages, %d packages" %
          (len(files), len(owner), len(set(owner.values()))), file=sys.stderr)
    for pkg, path in outside:
        print("dependency-check: %s (package %s) is outside tools/install-deps.sh's closure" % (path, pkg),
              file=sys.stderr)
    for path in unowned:
        print("dependency-check: %s belongs to no Debian package" % path, file=sys.stderr)
    if outside or unowned:
        sys.exit("dependency-check: FAILED: install the files above through tools/install-deps.sh")
    print("dependency-check: every file opened belongs to the install list's dependency closure", file=sys.stderr)


if __name__ == "__main__":
    main()
