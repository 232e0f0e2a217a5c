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


def owners(files):
    owner = {}
    for path in sorted(files):
        for candidate in (path, os.path.realpath(path), re.sub(r"^/usr/(lib|bin|sbin)", r"/\1", path)):
            result = subprocess.run(["dpkg-query", "-S", candidate], capture_output=True, text=True)
            if result.returncode == 0:
                owner[path] = result.stdout.split(":")[0].split(",")[0].strip()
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
    for i, step in enumerate(steps):
        traces.append(os.path.join(work, "trace-%d.txt" % i))
        traced(step, traces[-1], work, env)

    files = set()
    for trace in traces:
        files |= opened_files(trace)
    owner = owners(files)
    outside = sorted((pkg, path) for path, pkg in owner.items() if pkg not in allowed)
    print("dependency-check: %d system files opened, %d in packages, %d packages" %
          (len(files), len(owner), len(set(owner.values()))), file=sys.stderr)
    shutil.rmtree(work, ignore_errors=True)
    if outside:
        for pkg, path in outside:
            print("dependency-check: %s (package %s) is outside tools/install-deps.sh's closure" % (path, pkg),
                  file=sys.stderr)
        sys.exit("dependency-check: FAILED: add the packages above to tools/install-deps.sh")
    print("dependency-check: every file opened belongs to the install list's dependency closure", file=sys.stderr)


if __name__ == "__main__":
    main()
