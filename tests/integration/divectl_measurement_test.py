#!/usr/bin/env python3
"""`divectl depth --wait` measures a manoeuvre only from every state of it: one lost state is exit 4
(measurement incomplete) with no figures, never a bound that passes.

  lost_state_is_an_error  a lockstep plant and autopilot; divectl depth 10 ft --wait is stopped (SIGSTOP,
      its DDS threads with it) right after the acknowledgement while the plant runs on more than twice the
      plant's state writer history (qos.yaml state.writer_depth) past the step seen when it stopped; the
      writer can then no longer repair what divectl missed. Continued, divectl exits 4 naming the lost states
      and the incomplete measurement, and prints no settling time.
  refused_state_is_an_error  the same, with the autopilot stopped after the acknowledgement (the lockstep
      plant then holds its step, so nothing can settle); a writer with the plant's credentials writes one
      valid state of the vehicle stamped an hour ahead. divectl refuses it as the services do
      (docs/wire-validation.md) and exits 4 naming it; continued, the autopilot flies on.

The clean run (0 states and statuses lost, Table 3 two-sided against the paper) is closed_loop_dds_test.py
lockstep_table3. Nothing sleeps: the stop lasts until a `divectl watch --once` shows the plant far enough on.
"""
import os
import signal
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import closed_loop_dds_test as cl  # noqa: E402  (claims this process's DDS domain)
from dive import config  # noqa: E402  (tools/ is on sys.path through cl)
from dive.harness import argument_parser, run_case, wait_until  # noqa: E402

EXIT_INCOMPLETE = 4  # services/divectl/commands.hpp kIncomplete


def lost_state_is_an_error(args):
    writer_depth = config.section("qos.yaml", "profiles", args.config)["state"]["writer_depth"]
    s = cl.System(args, ["--mode", "lockstep"])
    try:
        # One stream (stderr into stdout): divectl flushes its acknowledgement line, read here before the stop.
        p = subprocess.Popen([s.exe("divectl"), "depth", "10", "--unit", "ft", "--wait", "--timeout-s", "120"],
                             env=s.env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            before = []
            for line in p.stdout:
                before.append(line)
                if line.startswith("requested depth"):
                    break
            assert before and before[-1].startswith("requested depth"), (before, p.poll())
            p.send_signal(signal.SIGSTOP)
            stopped_at = s.state()["step"]  # divectl took nothing after this step
            needed = stopped_at + 2 * writer_depth
            reached = wait_until(f"the plant past step {needed}",
                                 lambda: (lambda step: step if step > needed else None)(s.state()["step"]), 60)
            print(f"divectl stopped at plant step {stopped_at} or before, continued at {reached}")
            p.send_signal(signal.SIGCONT)
            out = "".join(before) + p.stdout.read()
            p.wait(timeout=120)
        finally:
            if p.poll() is None:
                p.send_signal(signal.SIGCONT)
                p.kill()
                p.wait()
        print(f"divectl -> rc {p.returncode}\n{out}")
        assert p.returncode == EXIT_INCOMPLETE, (p.returncode, out)
        assert "were not received (the reader fell behind the plant)" in out, out
        assert "measurement incomplete" in out, out
        assert "settled at" not in out, out
    finally:
        s.close()


def refused_state_is_an_error(args):
    s = cl.System(args, ["--mode", "lockstep"])
    autopilot = s.procs["dive-autopilot"]
    try:
        p = subprocess.Popen([s.exe("divectl"), "depth", "10", "--unit", "ft", "--wait", "--timeout-s", "120"],
                             env=s.env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            before = []
            for line in p.stdout:
                before.append(line)
                if line.startswith("requested depth"):
                    break
            assert before and before[-1].startswith("requested depth"), (before, p.poll())
            autopilot.send_signal(signal.SIGSTOP)
            # divectl's reader and the stopped autopilot's (still matched: its lease outlives this).
            r = s.raw("--enclave", "plant", "state", "--ahead-s", "3600", "--readers", "2")
            assert r.returncode == 0, r
            out = "".join(before) + p.stdout.read()
            p.wait(timeout=60)
        finally:
            autopilot.send_signal(signal.SIGCONT)
            if p.poll() is None:
                p.kill()
                p.wait()
        print(f"divectl -> rc {p.returncode}\n{out}")
        assert p.returncode == EXIT_INCOMPLETE, (p.returncode, out)
        assert "states were refused (first at step" in out and "ahead of the receiver's clock" in out, out
        assert "measurement incomplete" in out and "settled at" not in out, out
    finally:
        s.close()


CASES = [lost_state_is_an_error, refused_state_is_an_error]

if __name__ == "__main__":
    p = argument_parser(CASES)
    p.add_argument("--raw-publisher", help="tests/integration raw_publisher executable (refused_state_is_an_error)")
    sys.exit(run_case(p.parse_args(), CASES))
