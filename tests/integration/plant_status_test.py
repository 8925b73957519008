#!/usr/bin/env python3
"""Integration tests (issue 9): the plant's status topic, the recorder on a failing disk, heartbeats.

Real processes on loopback DDS in a test-unique domain (closed_loop_dds_test.py's helpers). Every wait
is a condition with a timeout: a divectl query repeated until a deadline, a process exit with a
timeout, or a dive-health probe repeated until a deadline; nothing sleeps for synchronisation.

  plant_status_topic     PlantStatus via `divectl status --json`: counters, the command source and the
                         wall stamp of its change (bracketed by the commanding process); recorded to
                         plant_status.csv by dive-record, whose last row matches the plant's final log.
  record_full_disk       dive-record whose vehicle_state.csv is /dev/full: exits 1 naming the file
                         ("No space left on device"); record_summary.json names the error.
  record_file_limit      dive-record under RLIMIT_FSIZE (a disk filling mid-recording): exits 1 naming
                         the file; the summary counts the samples received and what may be unwritten.
  record_unwritable_file an output file that cannot be opened: exits 1 naming it.
  heartbeat_stop_cont    dive-plant --heartbeat-file: dive-health healthy while it runs, unhealthy
                         once it is SIGSTOPped, healthy again after SIGCONT.
"""
import csv
import json
import os
import re
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import closed_loop_dds_test as cl  # noqa: E402  (claims this process's DDS domain)
from closed_loop_dds_test import wait_until  # noqa: E402  (dive.harness's)
from dive.harness import argument_parser, run_case  # noqa: E402  (tools/ is on sys.path through cl)


def start_recorder(s, out_dir, preexec_fn=None):
    return subprocess.Popen([s.exe("dive-record"), "--out", out_dir], env=s.env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, preexec_fn=preexec_fn)


def finish(p, timeout=30):
    """(exit code, output) of a process that is expected to exit on its own."""
    out, _ = p.communicate(timeout=timeout)
    sys.stdout.write(f"[dive-record] {out}")
    return p.returncode, out


def plant_status_topic(args):
    out_dir = tempfile.mkdtemp(prefix="plant_status_test.")
    s = cl.System(args, ["--mode", "realtime"], autopilot=False, capture_plant=True)
    rec = start_recorder(s, out_dir)
    try:
        st = wait_until("a plant status", lambda: s.plant_status(), 60)
        print(f"first status: {json.dumps(st)}")
        assert st["mode"] == "realtime" and st["rate_hz"] == 50.0, st
        assert st["command_source"] == "" and st["command_source_changes"] == 0, st
        assert st["source_changed_ns"] == 0 and st["commands_applied"] == 0, st
        assert st["command_timed_out"] is True, st  # no command ever: safe planes
        # A source change is stamped when the plant applies the command, at its next step: after the
        # commanding process starts, and possibly after it returns (its writes are acknowledged on
        # delivery to the plant's reader, up to one 20 ms step before the plant takes them). It is
        # published at once, so the status that shows it is read after the stamp.
        before_ns = time.time_ns()
        r = s.raw("command", "--bow", "0.01", "--stern", "0", "--count", "5", "--source-id", "fuzz")
        after_ns = time.time_ns()
        assert r.returncode == 0, (r.returncode, r.stderr)
        st = wait_until("the source change to 'fuzz'",
                        lambda: (lambda p: p if p and p["command_source"] == "fuzz" else None)(s.plant_status()), 30)
        seen_ns = time.time_ns()
        print(f"after 5 'fuzz' commands: {json.dumps(st)}; stamped "
              f"{(st['source_changed_ns'] - after_ns) * 1e-6:+.1f} ms after raw_publisher returned")
        assert st["previous_command_source"] == "" and st["command_source_changes"] == 1, st
        assert before_ns <= st["source_changed_ns"] <= seen_ns, (before_ns, st["source_changed_ns"], seen_ns)
        logged = s.plant_log.wait_for(r"command source '' -> 'fuzz' at step (\d+) \(wall (\d+) ns\)", 10)
        assert logged and int(logged.group(2)) == st["source_changed_ns"], (logged, st)
        assert int(logged.group(1)) == st["source_changed_step"], (logged.group(0), st)
        # Periodic publication carries the counters on: applied commands, then rejected ones. A status
        # stamped after raw_publisher returned counts every command it wrote that the plant took (one may
        # miss its step on a loaded machine and be replaced by the next in the plant's reader).
        def status_after(t_ns, pred=lambda p: True):
            return lambda: (lambda p: p if p and p["stamp_ns"] > t_ns and pred(p) else None)(s.plant_status())

        st = wait_until("a status after the 'fuzz' commands", status_after(after_ns), 30)
        fuzz_applied = st["commands_applied"]
        assert 1 <= fuzz_applied <= 5 and st["commands_rejected"] == 0, st
        r = s.raw("command", "--bow", "nan", "--stern", "0", "--count", "3", "--source-id", "bad")
        assert r.returncode == 0, (r.returncode, r.stderr)
        st = wait_until("3 rejected commands", lambda: (lambda p: p if p and p["commands_rejected"] >= 3 else None)(
            s.plant_status()), 30)
        assert st["commands_rejected"] == 3 and st["command_source"] == "fuzz", st  # a rejected command is no source
        # Valid commands from a second source: a second change, previous source named.
        r = s.raw("command", "--bow", "0", "--stern", "0", "--count", "2", "--source-id", "second")
        after_ns = time.time_ns()
        assert r.returncode == 0, (r.returncode, r.stderr)
        st = wait_until("the source change to 'second'",
                        status_after(after_ns, lambda p: p["command_source"] == "second"), 30)
        assert st["previous_command_source"] == "fuzz" and st["command_source_changes"] == 2, st
        assert fuzz_applied < st["commands_applied"] <= fuzz_applied + 2, (fuzz_applied, st)
        applied_total = st["commands_applied"]
        assert st["states_published"] > 0 and st["state_write_errors"] == 0, st
    finally:
        try:
            s.close()  # the plant first: its final status goes to a recorder still running
        finally:
            rec.terminate()
    rc, _ = finish(rec)
    assert rc == 0, f"dive-record exited {rc}"
    m = s.plant_log.find(r"stopped after (\d+) steps .*?(\d+) overruns, (\d+) rejected commands.*?"
                         r"(\d+) commands applied, (\d+) command source changes")
    assert m, "no final plant log line"
    steps, overruns, rejected, applied, changes = (int(x) for x in m[-1].groups())
    rows = list(csv.DictReader(open(os.path.join(out_dir, "plant_status.csv"))))
    assert len(rows) >= 3, rows
    last = rows[-1]  # the plant's final status, sent as it stopped (the recorder is stopped after it)
    print(f"{len(rows)} recorded plant statuses; last: {last}")
    assert int(last["step"]) == steps and int(last["overruns"]) == overruns, (last, m[-1].group(0))
    assert (int(last["commands_rejected"]), int(last["commands_applied"])) == (rejected, applied), (last, m[-1].group(0))
    assert (rejected, applied) == (3, applied_total), (rejected, applied, applied_total)
    assert int(last["command_source_changes"]) == changes == 2 and last["command_source"] == "second", last
    changed = [r for r in rows if r["source_changed_ns"] != "0"]
    assert changed and changed[0]["command_source"] == "fuzz", changed[:1]
    summary = json.load(open(os.path.join(out_dir, "record_summary.json")))
    ps = next(t for t in summary if t["topic"] == "dive/plant_status")
    assert ps["samples"] == len(rows) and ps["lost"] == 0 and "write_error" not in ps, ps
    shutil.rmtree(out_dir)


def expect_write_failure(rc, out, summary_path, file_name, error_pattern):
    assert rc == 1, f"dive-record exited {rc}, expected 1"
    m = re.search(rf"cannot write \S*{re.escape(file_name)}: ({error_pattern})", out)
    assert m, f"no error naming {file_name} ({error_pattern}) in: {out}"
    summary = json.load(open(summary_path))
    entry = next(t for t in summary if t.get("file") == file_name)
    print(f"summary entry: {entry}")
    assert re.search(rf"{re.escape(file_name)}: ({error_pattern})", entry["write_error"]), entry
    assert all(t["recording_stopped_early"] for t in summary), summary
    return entry


def record_full_disk(args):
    out_dir = tempfile.mkdtemp(prefix="record_full_disk.")
    os.symlink("/dev/full", os.path.join(out_dir, "vehicle_state.csv"))
    s = cl.System(args, ["--mode", "realtime"], autopilot=False)
    rec = start_recorder(s, out_dir)
    try:
        rc, out = finish(rec)
        expect_write_failure(rc, out, os.path.join(out_dir, "record_summary.json"), "vehicle_state.csv",
                             "No space left on device")
    finally:
        if rec.poll() is None:
            rec.kill()
        s.close()
    shutil.rmtree(out_dir)


def record_file_limit(args):
    # RLIMIT_FSIZE makes write(2) fail with EFBIG once a file reaches the limit: a disk that fills up
    # while recording. SIGXFSZ (which would kill the process) is ignored, as it is inherited over exec.
    limit = 64 * 1024  # vehicle_state.csv (50 Hz, ~150 B a row) reaches it within ~10 s; the summary stays below

    def limit_file_size():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    out_dir = tempfile.mkdtemp(prefix="record_file_limit.")
    s = cl.System(args, ["--mode", "realtime"], autopilot=False)
    rec = start_recorder(s, out_dir, preexec_fn=limit_file_size)
    try:
        rc, out = finish(rec, timeout=120)
        entry = expect_write_failure(rc, out, os.path.join(out_dir, "record_summary.json"), "vehicle_state.csv",
                                     "File too large")
        assert entry["samples"] > 100, entry  # it recorded before the disk "filled"
        assert 0 < entry["rows_unwritten"] <= entry["samples"], entry
        size = os.path.getsize(os.path.join(out_dir, "vehicle_state.csv"))
        assert size <= limit, size
    finally:
        if rec.poll() is None:
            rec.kill()
        s.close()
    shutil.rmtree(out_dir)


def record_unwritable_file(args):
    out_dir = tempfile.mkdtemp(prefix="record_unwritable.")
    os.mkdir(os.path.join(out_dir, "plant_status.csv"))  # a directory where the file goes: fails even for root
    env = cl.case_env(args)
    r = subprocess.run([os.path.join(args.bin_dir, "dive-record", "dive-record"), "--out", out_dir], env=env,
                       capture_output=True, text=True, timeout=60)
    print(r.stdout, r.stderr)
    assert r.returncode == 1, r.returncode
    assert re.search(r"cannot write \S*plant_status\.csv: Is a directory", r.stdout + r.stderr), r.stdout
    shutil.rmtree(out_dir)


def heartbeat_stop_cont(args):
    hb_dir = tempfile.mkdtemp(prefix="heartbeat_test.")
    hb = os.path.join(hb_dir, "plant.heartbeat")
    health = os.path.join(args.bin_dir, "dive-health", "dive-health")
    max_age = "1"

    def probe():
        r = subprocess.run([health, hb, "--max-age-s", max_age], capture_output=True, text=True, timeout=10)
        return r.returncode, r.stdout.strip()

    rc, msg = probe()
    assert rc == 1 and "cannot read" in msg, (rc, msg)  # before the service ran: unhealthy, file named
    s = cl.System(args, ["--mode", "realtime", "--heartbeat-file", hb, "--heartbeat-interval-ms", "100"],
                  autopilot=False)
    plant = s.procs["dive-plant"]
    try:
        print(wait_until("a fresh heartbeat", lambda: (lambda r: r[1] if r[0] == 0 else None)(probe()), 30))
        plant.send_signal(signal.SIGSTOP)
        t_stop = time.monotonic()
        msg = wait_until("a stale heartbeat", lambda: (lambda r: r[1] if r[0] == 1 else None)(probe()), 10)
        took = time.monotonic() - t_stop
        print(f"stopped plant: '{msg}' after {took:.2f} s")
        assert "stale" in msg and took >= 0.5, (msg, took)  # not stale before max age minus one interval
        plant.send_signal(signal.SIGCONT)
        print(wait_until("a fresh heartbeat after SIGCONT", lambda: (lambda r: r[1] if r[0] == 0 else None)(probe()), 10))
    finally:
        plant.send_signal(signal.SIGCONT)
        s.close()
    shutil.rmtree(hb_dir)


CASES = [plant_status_topic, record_full_disk, record_file_limit, record_unwritable_file, heartbeat_stop_cont]

if __name__ == "__main__":
    p = argument_parser(CASES)
    p.add_argument("--raw-publisher", help="tests/integration raw_publisher executable")
    sys.exit(run_case(p.parse_args(), CASES))
