"""tools/dive/bench.sh, the start every bench script shares (bench_start), run by bash in a scratch lock
directory: the build check, the exported environment, the domain claim and the scratch directory's cleanup."""
import fcntl
import os
import subprocess

from dive import ROOT

BENCH_SH = os.path.join(ROOT, "tools", "dive", "bench.sh")
EXIT_NOT_RUNNABLE = 2


def bench_bash(script, lock_dir, first_id=1):
    env = dict(os.environ, DIVE_DOMAIN_LOCK_DIR=str(lock_dir), BENCH_DOMAIN=str(first_id))
    return subprocess.run(["bash", "-euo", "pipefail", "-c", f'source "{BENCH_SH}"; {script}'], cwd="/", env=env,
                          capture_output=True, text=True, timeout=30)


def test_bench_start_names_an_executable_that_is_not_built(tmp_path):
    r = bench_bash("bench_start bench-x 1 services/no-such/no-such; echo reached", tmp_path)
    assert r.returncode == EXIT_NOT_RUNNABLE
    assert r.stderr.startswith(f"bench-x: {ROOT}/build/default/services/no-such/no-such not built")
    assert "reached" not in r.stdout


def test_bench_start_claims_domains_exports_the_loopback_setup_and_cleans_up(tmp_path):
    report = ('bench_start bench-x 2; echo "$PWD|$B|${DIVE_CLAIMED_DOMAINS[*]}|$CYCLONEDDS_URI|$DIVE_CONFIG|'
              '$DIVE_DDS_INTERFACE|$tmp"')
    r = bench_bash(report, tmp_path / "locks", first_id=7)
    assert r.returncode == 0, r.stderr
    pwd, build, domains, uri, config, interface, scratch = r.stdout.strip().split("|")
    assert (pwd, build) == (ROOT, os.path.join(ROOT, "build", "default"))
    assert domains == "7 8"
    assert uri == f"file://{ROOT}/config/cyclonedds.xml" and config == os.path.join(ROOT, "config")
    assert interface == "lo"
    assert scratch and not os.path.exists(scratch), "the scratch directory outlived the bench"


def test_bench_start_refuses_when_the_domains_are_held(tmp_path):
    lock_dir = tmp_path / "locks"
    lock_dir.mkdir()
    # Ids 229 and 230 (the last) held by this test, so from 228 only one is left for the bench.
    held = [open(lock_dir / f"{i}.lock", "w") for i in (229, 230)]
    try:
        for f in held:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        r = bench_bash("bench_start bench-x 2", lock_dir, first_id=228)
    finally:
        for f in held:
            f.close()
    assert r.returncode == EXIT_NOT_RUNNABLE
    assert r.stderr.startswith(f"bench-x: no 2 free DDS domain id(s) in {lock_dir}")
